# gateway: requests from the benchmarks (docs/deploy.md, "Sizing").
apiVersion: apps/v1
kind: Deployment
metadata: {name: gateway, labels: {app: gateway}}
spec:
  replicas: 1
  strategy: {type: Recreate}   # one instance at a time: it owns the devices
  selector: {matchLabels: {app: gateway}}
  template:
    metadata: {labels: {app: gateway}}
    spec:
      nodeSelector: {designate.io/robot: "true"}   # beside the devices: the robot computer.
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: gateway
          image: designate-hardware-gateway
          args: ["--listen", "0.0.0.0:50051", "--config", "/etc/designate/gateway.yaml"]
          ports: [{name: grpc, containerPort: 50051}]
          readinessProbe: {grpc: {port: 50051}, periodSeconds: 5}
          livenessProbe: {grpc: {port: 50051}, periodSeconds: 10, failureThreshold: 3, initialDelaySeconds: 10}
          resources:
            requests: {cpu: "1000m", memory: 512Mi}
            limits: {cpu: "2000m", memory: 1Gi}
          securityContext: {allowPrivilegeEscalation: false, readOnlyRootFilesystem: true, capabilities: {drop: [ALL]}}
          volumeMounts:
            - {name: config, mountPath: /etc/designate, readOnly: true}
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: config, configMap: {name: designate-config}}
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata: {name: gateway}
spec:
  selector: {app: gateway}
  ports: [{name: grpc, port: 50051, targetPort: grpc}]
