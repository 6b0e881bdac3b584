# Sourced by the cluster tests, with `name` (the test's, for messages and its directory), `src`
# (the source tree) and `logs` (globs under the work directory, printed with the daemons' logs
# on failure) set: makes the work directory, starts a single-node Slurm in it
# (docker/slurm/local-cluster.sh) and exports its SLURM_CONF, and stops the daemons by their pid
# files and removes the directory whatever happens. A machine without a cgroup file system (a
# bare chroot) cannot run slurmd at all: the machine's limit, said as such (exit 77, ctest:
# skipped), not a result. CI's machine runs it.
work=$(mktemp -d "${TMPDIR:-/tmp}/hstsim-$name.XXXXXX")
cleanup() {
  "$src/docker/slurm/local-cluster.sh" stop "$work/cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "${name}_test: $*" >&2
  local pattern f
  for pattern in cluster/log/*.log cluster/munge/munged.log "${logs[@]}"; do
    for f in "$work"/$pattern; do
      [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; } >&2
    done
  done
  exit 1
}

rc=0
"$src/docker/slurm/local-cluster.sh" start "$work/cluster" || rc=$?
if [ $rc = 3 ]; then
  echo "${name}_test: skipped: slurmd cannot run on this machine (no cgroup file system)"
  exit 77
fi
[ $rc = 0 ] || fail "the single-node cluster did not start (exit $rc)"
export SLURM_CONF=$work/cluster/slurm.conf
