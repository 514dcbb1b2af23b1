# More replicas when the CPUs are busy: a replica's two workers fill its two
# CPUs near their frames/s ceiling, so 70% leaves room for a burst while a
# new pod starts (a second start reads the baked files: under a second).
#
# The alternative, closer to what users feel: the render queue's depth,
# glserve_queue_depth of /metrics, through the Prometheus adapter
# (prometheus-adapter rule: seriesQuery 'glserve_queue_depth', as a Pods
# metric), target an average of 4 waiting renders per pod:
#   metrics:
#     - type: Pods
#       pods:
#         metric: {name: glserve_queue_depth}
#         target: {type: AverageValue, averageValue: "4"}
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: glserve
  labels: {app.kubernetes.io/name: glserve}
spec:
  scaleTargetRef: {apiVersion: apps/v1, kind: Deployment, name: glserve}
  minReplicas: 2
  maxReplicas: 12
  metrics:
    - type: Resource
      resource:
        name: cpu
        target: {type: Utilization, averageUtilization: 70}
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 300   # a model's frames move when a pod goes: not for every lull
