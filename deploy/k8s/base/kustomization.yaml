# One robot: kubectl apply -k deploy/k8s/base. For a fleet, one overlay per robot (fleet/robot-a is the
# pattern): kubectl apply -k deploy/k8s/fleet/robot-a. Images: push deploy/build-images.sh's to your
# registry and set them below; the robot's node needs the label designate.io/robot=true (or the
# robot's name, in a fleet overlay).
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: designate
resources: [namespace.yaml, robot.yaml]
configMapGenerator:
  - name: designate-config
    files: [config/gateway.yaml, config/orchestrator.yaml]
images:
  - {name: designate-hardware-gateway, newName: localhost/designate-hardware-gateway, newTag: latest}
  - {name: designate-perception, newName: localhost/designate-perception, newTag: latest}
  - {name: designate-kinematics, newName: localhost/designate-kinematics, newTag: latest}
  - {name: designate-orchestrator, newName: localhost/designate-orchestrator, newTag: latest}
