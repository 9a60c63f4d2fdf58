#!/usr/bin/env bash
# A single-node Slurm cluster on localhost (munged, slurmctld, slurmd) in a folder of its own,
# configured from tools/slurm/local-cluster/slurm.conf.in, with a munge key made for it.
#   local-cluster.sh start DIR [OWNER_PID]   start it; SLURM_CONF=DIR/slurm.conf for sbatch & co.
#                                            With OWNER_PID, a watchdog stops it when that
#                                            process ends (a test that crashes leaves nothing).
#   local-cluster.sh stop DIR                stop every daemon it started (by their pid files)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cmd=${1:?start|stop}; dir=${2:?DIR}

stop() {
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
  done
}

start() {
  for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" >/dev/null || { echo "error: $tool not found (Debian: slurm-wlm, munge)" >&2; exit 77; }
  done
  mkdir -p "$dir"/{munge,state,spool,log}
  chmod 700 "$dir/munge"
  # munge: a key of our own, a socket in DIR; --force: it refuses folders other users can write
  # to, and a test's temporary folder may sit in one.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  # Ports from the folder's name, so that two clusters on one machine do not collide.
  local base=$(( 20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000 * 2 ))
  # The node as slurmd sees this machine (CPUs, sockets, memory), named localhost.
  local node
  node=$(slurmd -C | head -1 | sed -e 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/')
  sed -e "s|@DIR@|$dir|g" -e "s|@HOST@|$(hostname -s)|g" -e "s|@USER@|$(id -un)|g" \
      -e "s|@CTLD_PORT@|$base|g" -e "s|@SLURMD_PORT@|$((base + 1))|g" -e "s|@NODE@|$node|" \
      "$here/local-cluster/slurm.conf.in" > "$dir/slurm.conf"
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -c -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF" -N localhost
  for _ in $(seq 150); do
    [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = "idle" ] && break
    sleep 0.2
  done
  if [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" != "idle" ]; then
    echo "error: $dir: the node did not come up (see $dir/log/)" >&2
    tail -5 "$dir"/log/*.log >&2 || true
    stop; exit 1
  fi
  if [ -n "${3:-}" ]; then
    ( while kill -0 "$3" 2>/dev/null; do sleep 1; done; "$here/local-cluster.sh" stop "$dir" ) >/dev/null 2>&1 &
  fi
  echo "SLURM_CONF=$SLURM_CONF"
}

case "$cmd" in
  start) start "$@" ;;
  stop) stop ;;
  *) echo "error: $cmd: expected start or stop" >&2; exit 2 ;;
esac
