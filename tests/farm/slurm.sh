#!/bin/bash
# A throw-away single-node Slurm on loopback, in a private folder (../shared/reference/slurm.md):
#   tests/farm/slurm.sh start DIR   munged, slurmctld -c, slurmd; prints SLURM_CONF=DIR/slurm.conf
#   tests/farm/slurm.sh stop DIR    stops the three (TERM, then KILL), waits until they are gone
# Needs root (slurmd runs jobs as their users) and slurmctld slurmd slurm-client munge.
# start exits 77 when Slurm cannot be started here (not root, not installed, a daemon failed).
set -u
cmd=${1:-}
DIR=${2:-}
[ -n "$cmd" ] && [ -n "$DIR" ] || { echo "usage: slurm.sh start|stop DIR" >&2; exit 2; }

# alive PID: the process exists and is no zombie (exited daemons linger as zombies: kill -0
# is not enough).
alive() {
  local st
  st=$(awk '/^State:/ { print $2 }' "/proc/$1/status" 2>/dev/null) || return 1
  [ -n "$st" ] && [ "$st" != Z ] && [ "$st" != X ]
}
pid_of() { [ -s "$DIR/$1.pid" ] && tr -dc 0-9 <"$DIR/$1.pid"; }

stop_all() {
  local name pid i
  for name in slurmd slurmctld munged; do
    pid=$(pid_of $name) || continue
    [ -n "$pid" ] || continue
    alive "$pid" && kill -TERM "$pid" 2>/dev/null
    for i in $(seq 50); do alive "$pid" || break; sleep 0.1; done
    if alive "$pid"; then
      kill -KILL "$pid" 2>/dev/null
      for i in $(seq 30); do alive "$pid" || break; sleep 0.1; done
    fi
    alive "$pid" && echo "slurm.sh: $name ($pid) does not stop" >&2
    rm -f "$DIR/$name.pid"
  done
  return 0
}

skip() { echo "slurm.sh: cannot start Slurm: $*" >&2; stop_all; exit 77; }

case "$cmd" in
stop) stop_all; exit 0 ;;
start) ;;
*) echo "usage: slurm.sh start|stop DIR" >&2; exit 2 ;;
esac

[ "$(id -u)" = 0 ] || skip "not root"
for b in munged slurmctld slurmd sbatch squeue; do
  command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] || skip "$b is not installed (apt-get install slurmctld slurmd slurm-client munge)"
done
PATH=$PATH:/usr/sbin
mkdir -p "$DIR"/{munge,state,spool,log}
DIR=$(cd "$DIR" && pwd)
id munge >/dev/null 2>&1 || skip "no munge user"
su -s /bin/sh munge -c "test -x '$DIR'" || skip "the munge user cannot reach $DIR (every folder above it must be searchable)"

# munge: a private socket, its folder owned by munge (0755), a 1024-byte key (0600).
chown munge: "$DIR/munge" && chmod 0755 "$DIR/munge"
head -c 1024 /dev/urandom >"$DIR/munge/munge.key"
chown munge: "$DIR/munge/munge.key" && chmod 0600 "$DIR/munge/munge.key"
SOCK=$DIR/munge/munge.socket
su -s /bin/sh munge -c "munged --socket='$SOCK' --key-file='$DIR/munge/munge.key' --pid-file='$DIR/munge/munged.pid' \
  --log-file='$DIR/munge/munged.log' --seed-file='$DIR/munge/munged.seed' --force" >"$DIR/log/munged.out" 2>&1 ||
  skip "munged failed: $(cat "$DIR/log/munged.out")"
for i in $(seq 50); do [ -s "$DIR/munge/munged.pid" ] && break; sleep 0.1; done
cp "$DIR/munge/munged.pid" "$DIR/munged.pid" 2>/dev/null || skip "munged wrote no pid"

# The node as slurmd sees it; 90 % of its memory.
NODE=$(slurmd -C 2>/dev/null | head -1 | sed 's/^NodeName=[^ ]*//; s/ RealMemory=[0-9]*//; s/ UpTime=.*//')
MEM=$(slurmd -C 2>/dev/null | head -1 | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
[ -n "$MEM" ] || skip "slurmd -C failed"
MEM=$((MEM * 9 / 10))
CONF=$DIR/slurm.conf
cat >"$CONF" <<CONF
ClusterName=hfxtest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
SlurmctldPort=$((20000 + RANDOM % 20000))
SlurmdPort=$((40001 + RANDOM % 20000))
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
MinJobAge=10
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
DependencyParameters=kill_invalid_depend
NodeName=localhost NodeAddr=127.0.0.1 $NODE RealMemory=$MEM State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$CONF
slurmctld -f "$CONF" -c >"$DIR/log/slurmctld.out" 2>&1 || skip "slurmctld failed: $(tail -3 "$DIR/log/slurmctld.out")"
slurmd -f "$CONF" -N localhost >"$DIR/log/slurmd.out" 2>&1 || skip "slurmd failed: $(tail -3 "$DIR/log/slurmd.out")"
# Up when the node is idle (deadline 15 s).
for i in $(seq 150); do
  st=$(sinfo -h -n localhost -o %t 2>/dev/null)
  case "$st" in idle*|mix*|alloc*) echo "SLURM_CONF=$CONF"; exit 0 ;; esac
  sleep 0.1
done
skip "the node is not idle after 15 s (sinfo: ${st:-nothing}; $(tail -2 "$DIR/log/slurmctld.log" 2>/dev/null))"
