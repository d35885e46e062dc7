# kinematics: requests from the benchmarks (docs/deploy.md, "Sizing").
apiVersion: apps/v1
kind: Deployment
metadata: {name: kinematics, labels: {app: kinematics}}
spec:
  replicas: 1
  strategy: {type: Recreate}   # one instance at a time: it owns its state
  selector: {matchLabels: {app: kinematics}}
  template:
    metadata: {labels: {app: kinematics}}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: kinematics
          image: designate-kinematics
          args: ["--listen", "0.0.0.0:50053"]
          ports: [{name: grpc, containerPort: 50053}]
          readinessProbe: {grpc: {port: 50053}, periodSeconds: 5}
          livenessProbe: {grpc: {port: 50053}, periodSeconds: 10, failureThreshold: 3, initialDelaySeconds: 10}
          resources:
            requests: {cpu: "500m", memory: 256Mi}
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
metadata: {name: kinematics}
spec:
  selector: {app: kinematics}
  ports: [{name: grpc, port: 50053, targetPort: grpc}]
