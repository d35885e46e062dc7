# One robot's four services in one pod, on the robot's computer (docs/deploy.md "Kubernetes").
# The gateway, perception and kinematics listen on the pod's loopback only, where the orchestrator
# finds them (its peers' defaults); only the orchestrator's port leaves the pod, through the
# Service. Probes: grpc.health.v1, through designate-health inside the container for the loopback
# ports (the kubelet's own gRPC probe dials the pod's address, which they do not listen on).
# Requests and limits from the benchmarks (docs/deploy.md, "Sizing").
apiVersion: apps/v1
kind: Deployment
metadata: {name: designate, labels: {app: designate}}
spec:
  replicas: 1
  strategy: {type: Recreate}   # one pod at a time: the gateway owns the devices, the orchestrator the audit log
  selector: {matchLabels: {app: designate}}
  template:
    metadata: {labels: {app: designate}}
    spec:
      nodeSelector: {designate.io/robot: "true"}   # beside the devices: the robot's computer.
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: gateway
          image: designate-hardware-gateway
          args: ["--listen", "127.0.0.1:50051", "--config", "/etc/designate/gateway.yaml"]
          readinessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50051"]}
            periodSeconds: 5
          livenessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50051"]}
            periodSeconds: 10
            initialDelaySeconds: 10
          resources:
            requests: {cpu: "1000m", memory: 512Mi}
            limits: {cpu: "2000m", memory: 1Gi}
          securityContext: {allowPrivilegeEscalation: false, readOnlyRootFilesystem: true, capabilities: {drop: [ALL]}}
          volumeMounts:
            - {name: config, mountPath: /etc/designate, readOnly: true}
            - {name: tmp, mountPath: /tmp}
        - name: perception
          image: designate-perception
          args: ["--listen", "127.0.0.1:50052"]
          readinessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50052"]}
            periodSeconds: 5
          livenessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50052"]}
            periodSeconds: 10
            initialDelaySeconds: 10
          resources:
            requests: {cpu: "500m", memory: 512Mi}
            limits: {cpu: "2000m", memory: 2Gi}
          securityContext: {allowPrivilegeEscalation: false, readOnlyRootFilesystem: true, capabilities: {drop: [ALL]}}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
        - name: kinematics
          image: designate-kinematics
          args: ["--listen", "127.0.0.1:50053"]
          readinessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50053"]}
            periodSeconds: 5
          livenessProbe:
            exec: {command: [/usr/local/bin/designate-health, --server, "127.0.0.1:50053"]}
            periodSeconds: 10
            initialDelaySeconds: 10
          resources:
            requests: {cpu: "500m", memory: 256Mi}
            limits: {cpu: "2000m", memory: 1Gi}
          securityContext: {allowPrivilegeEscalation: false, readOnlyRootFilesystem: true, capabilities: {drop: [ALL]}}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
        - name: orchestrator
          image: designate-orchestrator
          args: ["--listen", "0.0.0.0:50050", "--config", "/etc/designate/orchestrator.yaml"]
          readinessProbe: {grpc: {port: 50050}, periodSeconds: 5}
          livenessProbe: {grpc: {port: 50050}, periodSeconds: 10, initialDelaySeconds: 10}
          resources:
            requests: {cpu: "200m", memory: 128Mi}
            limits: {cpu: "1000m", memory: 512Mi}
          securityContext: {allowPrivilegeEscalation: false, readOnlyRootFilesystem: true, capabilities: {drop: [ALL]}}
          volumeMounts:
            - {name: config, mountPath: /etc/designate, readOnly: true}
            - {name: tmp, mountPath: /tmp}
            - {name: audit, mountPath: /var/lib/designate}
      volumes:
        - {name: config, configMap: {name: designate-config}}
        - {name: tmp, emptyDir: {}}
        - {name: audit, persistentVolumeClaim: {claimName: designate-audit}}
---
# The OCUs' way in: the orchestrator only.
apiVersion: v1
kind: Service
metadata: {name: designate}
spec:
  selector: {app: designate}
  # targetPort by number: the container declares no ports (podman kube play turns a declared port
  # into a host port mapping, which a pod without a network refuses).
  ports: [{name: grpc, port: 50050, targetPort: 50050}]
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata: {name: designate-audit}
spec:
  accessModes: [ReadWriteOnce]
  resources: {requests: {storage: 1Gi}}
