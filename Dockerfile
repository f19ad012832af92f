# smd-server (with smd-client and the offline smd tool) as a container image.
#
#   podman build --format docker -t smd:latest .          # or docker build -t smd:latest .
#   podman run -p 50051:50051 -p 9464:9464 smd:latest
#
# Stages "deps" and "builder" install the build dependencies with the project's own script
# (scripts/install-deps.sh, as the README's commands do) and compile the three binaries.
# Stage "runtime" is Debian with only those binaries, the bundled model and the shared
# libraries they load (their ldd closure), run as a non-root user. Server flags come from
# SMD_* environment variables or arguments after the image name (docs/SERVER.md).
#
# CUDA: build with --build-arg LIBTORCH_URL=<a CUDA LibTorch zip from pytorch.org, e.g.
# https://download.pytorch.org/libtorch/cu121/libtorch-cxx11-abi-shared-with-deps-2.3.1%2Bcu121.zip>:
# CMake then uses it instead of Debian's CPU LibTorch 1.13 (the ldd closure carries its
# CUDA libraries into the image). Run with the NVIDIA driver on the host and the NVIDIA
# Container Toolkit (--gpus all, or the CDI device nvidia.com/gpu=all) and
# SMD_DEVICE=cuda. docs/DEPLOY.md has the details.
#
# Build caching: mounting a ccache directory at /ccache (podman build -v DIR:/ccache)
# reuses compiled objects between image builds (scripts/container-image.sh does).
ARG BASE=debian:bookworm

# Stage "deps": the base with the build dependencies, no sources (scripts/test.sh builds it
# early, beside the host build, as its downloads are the slowest part of the image).
FROM ${BASE} AS deps
# Only the script, so editing sources does not re-run the package installation.
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN SMD_DEPS=build /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
# CUDA: NVIDIA-built LibTorch 2.x replaces Debian's CPU LibTorch 1.13 for CMake.
ARG LIBTORCH_URL=""
RUN if [ -n "$LIBTORCH_URL" ]; then \
      apt-get update -qq && apt-get install -y -qq --no-install-recommends curl unzip && \
      curl -fsSL -o /tmp/libtorch.zip "$LIBTORCH_URL" && unzip -q /tmp/libtorch.zip -d /opt && \
      rm -rf /tmp/libtorch.zip /var/lib/apt/lists/*; \
    fi
FROM deps AS builder
COPY . /src
WORKDIR /src
# LANG as scripts/build.sh sets it: ccache hashes the locale.
ENV CCACHE_DIR=/ccache CCACHE_BASEDIR=/src CCACHE_NOHASHDIR=1 CCACHE_COMPILERCHECK=content \
    LANG=C.UTF-8
# Build inside /src (as the host builds inside its checkout), so that ccache's keys,
# relative to CCACHE_BASEDIR, are the same as the host's and its objects are reused.
RUN prefix=""; if [ -d /opt/libtorch ]; then prefix="-DCMAKE_PREFIX_PATH=/opt/libtorch"; fi && \
    cmake -S . -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSMD_BUILD_TESTS=OFF \
      -DSMD_BUILD_BENCH=OFF $prefix && \
    cmake --build /src/build --target smd-server smd-client smd && \
    mkdir -p /out/bin /out/lib /out/models && \
    cp build/server/smd-server build/client/smd-client build/tools/smd /out/bin/ && \
    strip --strip-debug /out/bin/* && \
    cp models/smd-default.smdmodel /out/models/ && \
    cp -r /usr/share/wordnet /out/wordnet && \
    ldd /out/bin/* | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u | \
      grep -v -E '/(libc|libm|libpthread|libdl|librt|ld-linux[^/]*)\.so' | \
      xargs -I{} cp -L {} /out/lib/

FROM ${BASE} AS runtime
COPY --from=builder /out/lib/ /usr/local/lib/smd/
COPY --from=builder /out/bin/ /usr/local/bin/
COPY --from=builder /out/models/ /opt/smd/models/
# WordNet's database (wordnet-base): the server maps prompts' unknown words through it.
COPY --from=builder /out/wordnet/ /usr/share/wordnet/
RUN echo /usr/local/lib/smd > /etc/ld.so.conf.d/smd.conf && ldconfig && \
    useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin smd && \
    ! ldd /usr/local/bin/smd-server /usr/local/bin/smd-client /usr/local/bin/smd | grep 'not found'
USER 10001
# gRPC and Prometheus /metrics.
EXPOSE 50051 9464
ENV SMD_MODEL=/opt/smd/models/smd-default.smdmodel \
    SMD_ADDRESS=0.0.0.0:50051 \
    SMD_METRICS_ADDRESS=0.0.0.0:9464
HEALTHCHECK --interval=10s --timeout=5s --start-period=60s --retries=3 \
  CMD ["smd-client", "health", "--server", "127.0.0.1:50051", "--deadline", "4"]
ENTRYPOINT ["smd-server"]
