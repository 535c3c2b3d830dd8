# nashgridd Deployment: stateless replicas behind the nashgrid Service, probed on /healthz and
# /readyz, drained on shutdown (preStop delay, then SIGTERM, then up to --shutdown-grace seconds).
# Their jobs live in the shared store (redis.yaml), so any replica answers for any job.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: nashgrid
  labels:
    app.kubernetes.io/name: nashgrid
    app.kubernetes.io/component: api
spec:
  replicas: 2
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: nashgrid
      app.kubernetes.io/component: api
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: nashgrid
        app.kubernetes.io/component: api
    spec:
      # preStop (5 s) + nashgridd's drain bound (--shutdown-grace, 30 s) + 10 s margin.
      terminationGracePeriodSeconds: 45
      automountServiceAccountToken: false
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: nashgrid
              app.kubernetes.io/component: api
      containers:
        - name: nashgridd
          image: nashgrid:0.2.0
          imagePullPolicy: IfNotPresent
          args: ["nashgridd"]
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            # The shared job store (redis.yaml): one queue and one result store for every replica;
            # a replica that dies mid-job has it run again by another after the claim timeout.
            - name: NASHGRID_JOB_STORE
              value: "redis://nashgrid-redis:6379/0"
            - name: NASHGRID_JOB_CLAIM_TIMEOUT
              value: "30"
            # One solver thread per CPU of the limit (rounded up).
            - name: NASHGRID_WORKERS
              valueFrom:
                resourceFieldRef:
                  containerName: nashgridd
                  resource: limits.cpu
                  divisor: "1"
            - name: NASHGRID_QUEUE
              value: "64"
            - name: NASHGRID_DEFAULT_TIME_LIMIT
              value: "10"
            # Below the drain bound, so a solve started just before SIGTERM still finishes.
            - name: NASHGRID_MAX_TIME_LIMIT
              value: "25"
            - name: NASHGRID_SHUTDOWN_GRACE
              value: "30"
            - name: NASHGRID_LOG_LEVEL
              value: "info"
          resources:
            requests:
              cpu: 500m
              memory: 128Mi
            limits:
              cpu: "2"
              memory: 1Gi
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 1
            failureThreshold: 30
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          lifecycle:
            # Let endpoints controllers and kube-proxy stop routing here before SIGTERM arrives.
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            runAsNonRoot: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            medium: Memory
            sizeLimit: 16Mi
