# ingress-nginx in front: the same rules as deploy/nginx/glserve.conf. A
# model's frames hash by the model in the query on a consistent ring (the
# page puts it there for POST /render too), uploads stream unbuffered up to
# the server's --max-upload-bytes, a failed render is tried on the next pod.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: glserve
  labels: {app.kubernetes.io/name: glserve}
  annotations:
    nginx.ingress.kubernetes.io/upstream-hash-by: "$arg_model"
    nginx.ingress.kubernetes.io/proxy-body-size: "64m"
    nginx.ingress.kubernetes.io/proxy-request-buffering: "off"
    nginx.ingress.kubernetes.io/proxy-read-timeout: "120"
    nginx.ingress.kubernetes.io/proxy-next-upstream: "error timeout http_503"
    nginx.ingress.kubernetes.io/proxy-next-upstream-tries: "3"
spec:
  ingressClassName: nginx
  rules:
    - http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: glserve
                port: {name: http}
