# ftma in a container: a build stage compiles the release binary (the project's aircraft and
# presets are inside it); the runtime image adds Mesa's Vulkan drivers (lavapipe, and the
# hardware drivers Mesa ships) and the jsbsim Python package, whose data holds JSBSim's own
# aircraft. Nothing else is needed at run time: `ftma train --config scratch-x31a`, or
# `ftma sweep run sweeps/smoke-lr-lambda`, works in any directory.
#
#   podman build -t ftma -f Containerfile .        # or: docker build -t ftma -f Containerfile .
#   podman run --rm -v "$PWD/runs:/runs" ftma train --config smoke --out /runs/smoke
#
# An NVIDIA GPU in the container needs the host's driver exposed (e.g. the NVIDIA Container
# Toolkit's CDI device, `--device nvidia.com/gpu=all`); the Vulkan loader then finds it.

FROM docker.io/library/rust:1.89-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock build.rs ./
COPY src src
COPY shaders shaders
COPY configs configs
COPY benches benches
COPY assets assets
RUN cargo build --release --locked && strip target/release/ftma

FROM docker.io/library/debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1 python3 python3-venv ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && python3 -m venv /opt/jsbsim \
 && /opt/jsbsim/bin/pip install --no-cache-dir --disable-pip-version-check "jsbsim==1.3.3"
COPY --from=build /src/target/release/ftma /usr/local/bin/ftma
# ftma asks this Python for the jsbsim package's data root (JSBSim's aircraft).
ENV FTMA_PYTHON=/opt/jsbsim/bin/python \
    FTMA_CACHE_DIR=/tmp/ftma-cache
WORKDIR /runs
ENTRYPOINT ["ftma"]
CMD ["--help"]
