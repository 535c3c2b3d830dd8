# The shared job store of the nashgrid replicas (NASHGRID_JOB_STORE in deployment.yaml): one Redis
# with its Service. One replica only: two unreplicated Redis would split the queue. No snapshots:
# jobs are working state kept for --job-retention; a restart empties the store and the daemons
# report not ready until it answers again. noeviction: a full Redis refuses writes (the daemons
# answer 503) rather than dropping jobs. For jobs that must survive a Redis restart, use a managed
# or replicated Redis with persistence and point NASHGRID_JOB_STORE at it instead.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: nashgrid-redis
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: job-store
spec:
  replicas: 1
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: nashgrid
      app.kubernetes.io/component: job-store
  template:
    metadata:
      labels:
        app.kubernetes.io/name: nashgrid
        app.kubernetes.io/component: job-store
    spec:
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 999
        runAsGroup: 999
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: redis
          image: redis:7.0-bookworm
          imagePullPolicy: IfNotPresent
          args: ["redis-server", "--save", "", "--appendonly", "no", "--maxmemory", "512mb",
                 "--maxmemory-policy", "noeviction"]
          ports:
            - name: redis
              containerPort: 6379
              protocol: TCP
          resources:
            requests:
              cpu: 100m
              memory: 64Mi
            limits:
              cpu: "1"
              memory: 640Mi
          livenessProbe:
            tcpSocket:
              port: redis
            periodSeconds: 10
            timeoutSeconds: 2
          readinessProbe:
            exec:
              command: ["redis-cli", "ping"]
            periodSeconds: 5
            timeoutSeconds: 2
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          emptyDir:
            sizeLimit: 16Mi
---
apiVersion: v1
kind: Service
metadata:
  name: nashgrid-redis
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: job-store
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: job-store
  ports:
    - name: redis
      port: 6379
      targetPort: redis
      protocol: TCP
