global:
  scrape_interval: 5s
  evaluation_interval: 5s
scrape_configs:
  - job_name: smd
    static_configs:
      - targets: ["127.0.0.1:SMD_METRICS_PORT"]
