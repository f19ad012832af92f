# A regular ClusterIP Service: one virtual IP, balanced per connection by kube-proxy.
# Fine for health checks and light use; gRPC keeps connections open, so heavy clients
# should use the headless Service and balance per call (smd-client does).
apiVersion: v1
kind: Service
metadata:
  name: smd-server
  labels:
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/component: server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
    - name: metrics
      port: 9464
      targetPort: metrics
      protocol: TCP
