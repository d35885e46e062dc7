# The hardware gateway on the built-in simulated rig, in real time. For a real robot, replace the
# hardware_gateway section with your drivers' (docs/hardware_gateway.md).
hardware_gateway:
  time_scale: 1
# Mutual TLS, and only the orchestrator and perception may call the gateway (docs/deploy.md
# "Roles"; give those two peers.tls with their own client certificates):
# server:
#   tls: {cert: /etc/designate/tls/server.pem, key: /etc/designate/tls/server.key, client_ca: /etc/designate/tls/internal-ca.pem,
#         allowed_clients: [orchestrator, perception]}
