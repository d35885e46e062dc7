# The peers are the services' defaults: 127.0.0.1:50051 (gateway), :50052 (perception), :50053
# (kinematics), on the pod's loopback.
orchestrator:
  audit_db: /var/lib/designate/designations.db   # on the PersistentVolumeClaim: it survives restarts.
# Mutual TLS for the OCUs (deploy/make-test-certs.sh makes test certificates; docs/deploy.md):
# server:
#   tls: {cert: /etc/designate/tls/server.pem, key: /etc/designate/tls/server.key, client_ca: /etc/designate/tls/ca.pem}
