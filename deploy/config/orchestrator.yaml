orchestrator:
  audit_db: /var/lib/designate/designations.db   # on a volume: it must survive restarts.
peers:
  gateway: gateway:50051
  perception: perception:50052
  kinematics: kinematics:50053
# Mutual TLS for the OCUs (deploy/make-test-certs.sh makes test certificates; docs/deploy.md):
# server:
#   tls: {cert: /etc/designate/tls/server.pem, key: /etc/designate/tls/server.key, client_ca: /etc/designate/tls/ca.pem}
