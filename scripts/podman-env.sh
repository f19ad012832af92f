# Sourced by the container scripts: podman (and podman-compose, which runs plain podman)
# with the settings these machines need (../shared/docs/CONTAINERS.md): runc instead of
# crun, cgroupfs, no default ulimits.
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
containers_conf="${XDG_CACHE_HOME:-$HOME/.cache}/smd/containers.conf"
mkdir -p "$(dirname "$containers_conf")"
printf '[containers]\ndefault_ulimits = []\n\n[engine]\nruntime = "runc"\ncgroup_manager = "cgroupfs"\n' \
  > "$containers_conf"
export CONTAINERS_CONF="$containers_conf"
PODMAN="podman --runtime runc --cgroup-manager=cgroupfs"
