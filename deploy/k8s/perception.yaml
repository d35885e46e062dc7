# perception: requests from the benchmarks (docs/deploy.md, "Sizing").
apiVersion: apps/v1
kind: Deployment
metadata: {name: perception, labels: {app: perception}}
spec:
  replicas: 1
  strategy: {type: Recreate}   # one instance at a time: it owns its state
  selector: {matchLabels: {app: perception}}
  template:
    metadata: {labels: {app: perception}}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: perception
          image: designate-perception
          args: ["--listen", "0.0.0.0:50052", "--config", "/etc/designate/perception.yaml"]
          ports: [{name: grpc, containerPort: 50052}]
          readinessProbe: {grpc: {port: 50052}, periodSeconds: 5}
          livenessProbe: {grpc: {port: 50052}, periodSeconds: 10, failureThreshold: 3, initialDelaySeconds: 10}
          resources:
            requests: {cpu: "500m", memory: 512Mi}
            limits: {cpu: "2000m", memory: 2Gi}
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
metadata: {name: perception}
spec:
  selector: {app: perception}
  ports: [{name: grpc, port: 50052, targetPort: grpc}]
