peers:
  gateway: gateway:50051   # camera ids in PixelToRay requests are looked up here.
# Mutual TLS, only the orchestrator may call perception, and perception shows its own certificate
# to the gateway (docs/deploy.md "Roles"):
# server:
#   tls: {cert: /etc/designate/tls/server.pem, key: /etc/designate/tls/server.key, client_ca: /etc/designate/tls/internal-ca.pem,
#         allowed_clients: [orchestrator]}
# and in peers above:
#   tls: {ca: /etc/designate/tls/internal-ca.pem, cert: /etc/designate/tls/perception.pem, key: /etc/designate/tls/perception.key}
