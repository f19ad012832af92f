apiVersion: apps/v1
kind: Deployment
metadata:
  name: smd-server
spec:
  replicas: 2
  revisionHistoryLimit: 3
  selector:
    matchLabels:
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/component: server
    spec:
      # The drain (SMD_GRACE_SECONDS = 30) plus the preStop pause must fit in here.
      terminationGracePeriodSeconds: 45
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: smd-server
          image: smd:latest
          imagePullPolicy: IfNotPresent
          envFrom:
            - configMapRef:
                name: smd-server-config
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: metrics
              containerPort: 9464
              protocol: TCP
          # The server answers health SERVING only after its warm-up generation, and
          # NOT_SERVING as soon as a drain begins, so readiness follows both.
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            failureThreshold: 36  # 3 minutes to load the model and warm up
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          lifecycle:
            preStop:
              # Endpoints controllers and client-side balancers take a few seconds to see
              # the pod go; keep serving meanwhile, then SIGTERM starts the drain.
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
