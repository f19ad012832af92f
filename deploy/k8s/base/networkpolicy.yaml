# gRPC from pods labelled smd-client=true (and from the same namespace's clients that
# carry it), /metrics from the monitoring namespace; nothing else reaches the pods, and
# they call out to nothing (the model is in the image).
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: smd-server
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/component: server
  policyTypes: ["Ingress", "Egress"]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              smd-client: "true"
        - namespaceSelector:
            matchLabels:
              smd-client: "true"
      ports:
        - port: grpc
          protocol: TCP
    - from:
        - namespaceSelector:
            matchLabels:
              kubernetes.io/metadata.name: monitoring
      ports:
        - port: metrics
          protocol: TCP
  egress: []
