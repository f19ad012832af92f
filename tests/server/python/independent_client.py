#!/usr/bin/python3
"""A gRPC client for smd-server written independently of smd's C++ code.

It generates Python stubs from the .proto files with Debian's protoc and grpc_python_plugin,
then, against a running server: checks health, lists services and fetches the API's file
descriptor through reflection, and runs N concurrent GenerateMotion calls for the server's
own body, reassembling every stream. Exit status 0 when everything holds; otherwise the
first failure is printed.

    independent_client.py --address 127.0.0.1:50051 --proto-dir proto --work-dir /tmp/x
"""
import argparse
import os
import subprocess
import sys
import threading


def generate_stubs(proto_dir, reflection_proto_dir, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    command = [
        # health.proto from its own folder: as grpc/health/v1/health.proto its Python module
        # would be grpc.health.v1, inside (and hidden by) the installed grpc package.
        "protoc", "-I", proto_dir, "-I", os.path.join(proto_dir, "grpc/health/v1"), "-I", reflection_proto_dir,
        "--python_out=" + out_dir, "--grpc_python_out=" + out_dir,
        "--plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin",
        "smd/v1/smd.proto", "health.proto", "reflection.proto",
    ]
    subprocess.run(command, check=True)
    sys.path.insert(0, out_dir)


def check(condition, message):
    if not condition:
        print("FAILED: " + message, file=sys.stderr)
        sys.exit(1)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--address", required=True)
    parser.add_argument("--proto-dir", required=True)
    parser.add_argument("--work-dir", required=True)
    parser.add_argument("--concurrency", type=int, default=16)
    parser.add_argument("--frames", type=int, default=24)
    args = parser.parse_args()

    generate_stubs(args.proto_dir, os.path.dirname(os.path.abspath(__file__)), args.work_dir)
    import grpc
    from google.protobuf import descriptor_pb2
    import health_pb2
    import health_pb2_grpc
    import reflection_pb2
    import reflection_pb2_grpc
    from smd.v1 import smd_pb2, smd_pb2_grpc

    channel = grpc.insecure_channel(args.address, options=[("grpc.max_receive_message_length", 64 << 20)])

    # Health: the whole server.
    status = health_pb2_grpc.HealthStub(channel).Check(health_pb2.HealthCheckRequest(), timeout=10).status
    check(status == health_pb2.HealthCheckResponse.SERVING, "health is %d, not SERVING" % status)

    # Reflection: the services, and the API's descriptor as the server describes it.
    reflection = reflection_pb2_grpc.ServerReflectionStub(channel)
    requests = [reflection_pb2.ServerReflectionRequest(list_services=""),
                reflection_pb2.ServerReflectionRequest(file_containing_symbol="smd.v1.MotionService")]
    responses = list(reflection.ServerReflectionInfo(iter(requests), timeout=10))
    services = {s.name for s in responses[0].list_services_response.service}
    for expected in ("smd.v1.MotionService", "grpc.health.v1.Health"):
        check(expected in services, "reflection lists %s, not %s" % (sorted(services), expected))
    files = [descriptor_pb2.FileDescriptorProto.FromString(b)
             for b in responses[1].file_descriptor_response.file_descriptor_proto]
    methods = {m.name for f in files for s in f.service if s.name == "MotionService" for m in s.method}
    check({"GenerateMotion", "GetModelInfo", "GetBody", "GetSpectralBasis"} <= methods,
          "reflected MotionService methods: %s" % sorted(methods))

    stub = smd_pb2_grpc.MotionServiceStub(channel)
    info = stub.GetModelInfo(smd_pb2.GetModelInfoRequest(), timeout=10)
    body = stub.GetBody(smd_pb2.GetBodyRequest(), timeout=10)
    check(len(body.vertices) == 12 * info.num_vertices, "GetBody: %d bytes" % len(body.vertices))

    texts = ["a person walks forward", "a person jumps", "a person waves with the right hand",
             "a person runs", "a person sits down"]
    results = [None] * args.concurrency

    def generate(i):
        request = smd_pb2.GenerateMotionRequest(
            request_id="python-%d" % i, text=texts[i % len(texts)], frames=args.frames,
            sampler=smd_pb2.SAMPLER_DDIM, steps=10, seed=100 + i)
        request.body.vertices = body.vertices
        request.outputs.vertices = True
        request.outputs.joints = True
        events, frames, vertex_bytes, joint_bytes, done = [], 0, 0, 0, None
        try:
            for response in stub.GenerateMotion(request, timeout=300):
                kind = response.WhichOneof("event")
                events.append(kind)
                if kind == "chunk":
                    if response.chunk.first_frame != frames:
                        raise RuntimeError("chunk starts at %d, expected %d" % (response.chunk.first_frame, frames))
                    frames += response.chunk.frame_count
                    vertex_bytes += len(response.chunk.vertices)
                    joint_bytes += len(response.chunk.joints)
                elif kind == "done":
                    done = response.done
            results[i] = (None, events, frames, vertex_bytes, joint_bytes, done)
        except Exception as error:  # the failure is reported below, with its call
            results[i] = (error, events, frames, vertex_bytes, joint_bytes, done)

    threads = [threading.Thread(target=generate, args=(i,)) for i in range(args.concurrency)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, (error, events, frames, vertex_bytes, joint_bytes, done) in enumerate(results):
        check(error is None, "call %d: %s" % (i, error))
        check(events[0] == "accepted", "call %d: first event %s" % (i, events[0]))
        check(events[-1] == "done" and done is not None, "call %d: no Done" % i)
        check("progress" in events, "call %d: no Progress" % i)
        check(frames == args.frames, "call %d: %d frames" % (i, frames))
        check(vertex_bytes == args.frames * info.num_vertices * 12, "call %d: %d vertex bytes" % (i, vertex_bytes))
        check(joint_bytes == args.frames * info.num_joints * 12, "call %d: %d joint bytes" % (i, joint_bytes))
        check(done.seed == 100 + i and done.steps == 10, "call %d: Done says seed %d steps %d" % (i, done.seed, done.steps))
    print("independent client: health SERVING, reflection lists %d services, %d concurrent calls OK"
          % (len(services), args.concurrency))


if __name__ == "__main__":
    main()
