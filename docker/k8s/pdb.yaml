# nashgrid PodDisruptionBudget: voluntary disruptions (node drains) keep at least one pod serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: nashgrid
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: api
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: nashgrid
      app.kubernetes.io/component: api
