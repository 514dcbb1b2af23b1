# glserve replicas that share one store (the ReadWriteMany claim of store.yaml).
# Each pod: --workers 2 GL contexts on llvmpipe, so 2 CPUs requested and
# limited (a worker fills a core; a limit below the workers would throttle
# frames, one above would be unused). The token comes from a Secret made once:
#   kubectl create secret generic glserve-token --from-literal=token="$(openssl rand -hex 24)"
apiVersion: apps/v1
kind: Deployment
metadata:
  name: glserve
  labels: {app.kubernetes.io/name: glserve}
spec:
  replicas: 3
  selector:
    matchLabels: {app.kubernetes.io/name: glserve}
  strategy:
    type: RollingUpdate
    rollingUpdate: {maxUnavailable: 0, maxSurge: 1}  # a new pod is ready before an old one goes
  template:
    metadata:
      labels: {app.kubernetes.io/name: glserve}
      annotations:
        prometheus.io/scrape: "true"   # /metrics: queue depth, stage histograms, frames
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 30
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        fsGroup: 10001
      containers:
        - name: glserve
          image: glserve:latest          # built from deploy/Containerfile
          args: ["serve", "--host", "0.0.0.0", "--port", "8080", "--workers", "2", "--store", "/var/lib/glserve"]
          command: ["/usr/local/bin/glserve"]
          ports:
            - {name: http, containerPort: 8080}
          env:
            - name: GLSERVE_TOKEN
              valueFrom:
                secretKeyRef: {name: glserve-token, key: token}
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}    # --max-gpu-bytes (1 GiB) of resident models, twice, and the heap
          # Ready once both GL workers are (the server listens only then); not
          # ready from SIGTERM on (the listener closes, /healthz says draining).
          readinessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 2
            failureThreshold: 1
          # Alive while at least one worker renders (/healthz is 503 "down" when none is left).
          livenessProbe:
            httpGet: {path: /healthz, port: http}
            periodSeconds: 10
            failureThreshold: 3
          startupProbe:                   # a first start bakes the --models files: give it a minute
            httpGet: {path: /healthz, port: http}
            periodSeconds: 2
            failureThreshold: 30
          lifecycle:
            # The endpoints controller takes the pod out of the Service when it
            # starts terminating, but kube-proxies and ingresses learn it a moment
            # later: keep accepting for 5 s, then SIGTERM (stop accepting, answer
            # what is in flight, exit 0).
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          volumeMounts:
            - {name: store, mountPath: /var/lib/glserve}
            - {name: tmp, mountPath: /tmp}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
      volumes:
        - name: store
          persistentVolumeClaim: {claimName: glserve-store}
        - name: tmp
          emptyDir: {}
