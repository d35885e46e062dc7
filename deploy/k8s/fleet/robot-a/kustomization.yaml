# Robot a of a fleet: its own namespace and names, on its own node (label the robot's computer
# designate.io/robot=robot-a). One such directory per robot; docs/deploy.md "A fleet".
# (bases and patchesJson6902: what Debian's kubectl 1.20, kustomize 2.0, reads.)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: robot-a-designate   # = the prefix + the base's namespace, so kustomize 2 and 5 agree
namePrefix: robot-a-
bases: [../../base]
patchesJson6902:
  - target: {group: apps, version: v1, kind: Deployment, name: designate}
    path: node.yaml
