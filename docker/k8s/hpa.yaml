# nashgrid HorizontalPodAutoscaler: solves are CPU-bound, so scale the Deployment on CPU use.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: nashgrid
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: api
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: nashgrid
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      # Solves come in bursts: wait before giving capacity back.
      stabilizationWindowSeconds: 300
