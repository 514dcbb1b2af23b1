# The replicas inside the cluster. The Service spreads connections at random;
# the Ingress (ingress.yaml) routes a model's frames to one replica by its id.
apiVersion: v1
kind: Service
metadata:
  name: glserve
  labels: {app.kubernetes.io/name: glserve}
spec:
  selector: {app.kubernetes.io/name: glserve}
  ports:
    - {name: http, port: 80, targetPort: http}
