# A headless Service: DNS returns every ready pod's IP, so a client balances per call
# across replicas (smd-client --server dns:///smd-server-headless.<ns>.svc:50051).
apiVersion: v1
kind: Service
metadata:
  name: smd-server-headless
  labels:
    app.kubernetes.io/component: server
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
