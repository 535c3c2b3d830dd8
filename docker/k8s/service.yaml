# nashgrid Service: a stable ClusterIP on port 80 spreading requests over the ready nashgridd pods.
apiVersion: v1
kind: Service
metadata:
  name: nashgrid
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: api
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: api
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
