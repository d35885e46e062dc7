# orchestrator: requests from the benchmarks (docs/deploy.md, "Sizing").
apiVersion: apps/v1
kind: Deployment
metadata: {name: orchestrator, labels: {app: orchestrator}}
spec:
  replicas: 1
  strategy: {type: Recreate}   # one instance at a time: it owns the audit log
  selector: {matchLabels: {app: orchestrator}}
  template:
    metadata: {labels: {app: orchestrator}}
    spec:
      securityContext: {runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001}
      containers:
        - name: orchestrator
          image: designate-orchestrator
          args: ["--listen", "0.0.0.0:50050", "--config", "/etc/designate/orchestrator.yaml"]
          ports: [{name: grpc, containerPort: 50050}]
          readinessProbe: {grpc: {port: 50050}, periodSeconds: 5}
          livenessProbe: {grpc: {port: 50050}, periodSeconds: 10, failureThreshold: 3, initialDelaySeconds: 10}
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
apiVersion: v1
kind: Service
metadata: {name: orchestrator}
spec:
  selector: {app: orchestrator}
  ports: [{name: grpc, port: 50050, targetPort: grpc}]
---
apiVersion: v1
kind: PersistentVolumeClaim
metadata: {name: designate-audit}
spec:
  accessModes: [ReadWriteOnce]
  resources: {requests: {storage: 1Gi}}
