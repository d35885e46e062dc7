# The whole stack on one machine (podman-compose or docker compose):
#   deploy/build-images.sh            # or build with deploy/containers/*.Containerfile
#   podman-compose -f deploy/compose.yaml up -d
# The orchestrator's port is published on the host's loopback only; to let OCUs in over a radio
# link, publish it on that interface with mutual TLS on (docs/deploy.md).
services:
  gateway:
    image: localhost/designate-hardware-gateway:latest
    command: ["--listen", "0.0.0.0:50051", "--config", "/etc/designate/gateway.yaml"]
    volumes: ["./config:/etc/designate:ro"]
    restart: unless-stopped
  perception:
    image: localhost/designate-perception:latest
    command: ["--listen", "0.0.0.0:50052", "--config", "/etc/designate/perception.yaml"]
    volumes: ["./config:/etc/designate:ro"]
    restart: unless-stopped
  kinematics:
    image: localhost/designate-kinematics:latest
    command: ["--listen", "0.0.0.0:50053"]
    restart: unless-stopped
  orchestrator:
    image: localhost/designate-orchestrator:latest
    command: ["--listen", "0.0.0.0:50050", "--config", "/etc/designate/orchestrator.yaml"]
    volumes: ["./config:/etc/designate:ro", "audit:/var/lib/designate"]
    ports: ["127.0.0.1:50050:50050"]
    depends_on: [gateway, perception, kinematics]
    restart: unless-stopped
volumes:
  audit: {}
