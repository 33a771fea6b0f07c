#!/usr/bin/env bash
# shellcheck disable=SC2317  # cleanup/on_signal run from traps
# Start a throw-away single-node Slurm cluster (munged + slurmctld + slurmd)
# whose whole state lives in DIR, run COMMAND against it, then stop exactly the
# daemons this script started (by the pids in DIR's pid files).
#
#   workflow/slurm/local_cluster.sh run DIR -- COMMAND [ARGS...]
#
# Exit status: COMMAND's status; 77 (CTest "skipped") when the cluster could
# not be brought up here; 2 on a usage error; 128+N when killed by signal N.
# See workflow/slurm/README.md.
set -euo pipefail

PROG=local_cluster.sh
SKIP=77
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)

say()  { printf '%s [%3ds]: %s\n' "$PROG" "$SECONDS" "$*" >&2; }
usage() {
    cat >&2 <<EOF
usage: $0 run DIR -- COMMAND [ARGS...]
  Starts a single-node Slurm cluster with its state in DIR, runs COMMAND with
  SLURM_CONF=DIR/etc/slurm.conf, stops the cluster, exits with COMMAND's status
  (77 if the cluster could not be started).
EOF
    exit 2
}

[[ $# -ge 4 && $1 == run && $3 == -- ]] || usage
DIR=$2
shift 3

# ---------------------------------------------------------------- state ----
STARTED_NAMES=()     # daemons we launched, in start order
STARTED_PIDFILES=()
STARTED_PIDS=()      # filled in once the pid file is readable
CMD_PID=
STOPPED=()           # pids we stopped (their zombies wait for init to reap them)
CLEANED=0
JOBCOMP_SKIP=0       # jobcomp.txt lines that predate this run
JOBCOMP_READY=0
SHIMLOG_SKIP=0       # shims.log lines that predate this run
CONF=

# Fail before COMMAND runs: one-line reason (+ log tail), exit 77.  The EXIT
# trap stops whatever had been started.
skip() {             # skip REASON [LOGFILE]
    say "SKIP: $1"
    if [[ -n ${2:-} && -s $2 ]]; then
        say "last lines of $2:"
        tail -n 20 "$2" | sed 's/^/  | /' >&2
    fi
    exit "$SKIP"
}

# Is PID alive and one of *our* daemons?  Checks the process name and that it
# runs with this cluster's SLURM_CONF in its environment (guards against pid
# reuse and against touching anybody else's munged/slurmd).
is_ours() {          # is_ours PID NAME
    local pid=$1 name=$2 comm
    [[ $pid =~ ^[0-9]+$ ]] || return 1
    comm=$( { cat "/proc/$pid/comm"; } 2>/dev/null) || return 1
    [[ $comm == "$name" ]] || return 1
    { tr '\0' '\n' <"/proc/$pid/environ"; } 2>/dev/null | grep -qxF "SLURM_CONF=$CONF"
}

# Alive and not a zombie (a daemon's exit shows as a zombie until init reaps it).
alive() {
    local st
    st=$(sed -E 's/^.*\) ([A-Za-z]).*$/\1/' "/proc/$1/stat" 2>/dev/null) || return 1
    [[ -n $st && $st != Z && $st != X ]]
}

stop_pid() {         # stop_pid NAME PID  (TERM, wait up to 15 s, then KILL)
    local name=$1 pid=$2 i
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do
        alive "$pid" || { say "stopped $name (pid $pid)"; STOPPED+=("$pid"); return 0; }
        sleep 0.1
    done
    kill -KILL "$pid" 2>/dev/null || true
    sleep 0.2
    STOPPED+=("$pid")
    say "stopped $name (pid $pid) with SIGKILL: it ignored SIGTERM for 15 s"
}

print_jobcomp() {
    local f=$DIR/jobcomp.txt
    say "job completion records of this run ($f):"
    if [[ ! -s $f ]] || (( $(wc -l <"$f") <= JOBCOMP_SKIP )); then
        printf '  (no job completed)\n' >&2
        return 0
    fi
    {
        printf '  %-7s %-10s %-19s %-19s %-8s %s\n' JOBID STATE START END EXIT NAME
        tail -n "+$((JOBCOMP_SKIP + 1))" "$f" | sed -E \
            's/^JobId=([^ ]*) .* Name=(.*) JobState=([^ ]*) .* StartTime=([^ ]*) EndTime=([^ ]*) .* ExitCode=([^ ]*).*$/\1 \3 \4 \5 \6 \2/' |
            while read -r id st t0 t1 ec name; do
                printf '  %-7s %-10s %-19s %-19s %-8s %s\n' "$id" "$st" "$t0" "$t1" "$ec" "$name"
            done
    } >&2
}

cleanup() {
    local rc=$? i name pid pidfile jobs n
    (( CLEANED )) && return 0
    CLEANED=1
    set +e
    trap '' INT TERM HUP

    if [[ -n $CMD_PID ]] && kill -0 "$CMD_PID" 2>/dev/null; then
        say "COMMAND (pid $CMD_PID) still running: sending SIGTERM"
        kill -TERM "$CMD_PID" 2>/dev/null
        for ((i = 0; i < 50; i++)); do kill -0 "$CMD_PID" 2>/dev/null || break; sleep 0.1; done
    fi

    # Jobs still queued or running would leave slurmstepd processes behind:
    # cancel them while slurmctld/slurmd/munged are still up.
    if (( ${#STARTED_PIDS[@]} >= 3 )) && is_ours "${STARTED_PIDS[1]}" slurmctld; then
        jobs=$(timeout 20 squeue -h -o %i 2>/dev/null | tr '\n' ' ')
        if [[ -n ${jobs// /} ]]; then
            say "cancelling jobs still in the queue: $jobs"
            # shellcheck disable=SC2086
            timeout 20 scancel $jobs 2>/dev/null
            for ((i = 0; i < 100; i++)); do
                [[ -z $(timeout 5 squeue -h -o %i 2>/dev/null) ]] && break
                sleep 0.2
            done
        fi
    fi

    # Stop in reverse start order: slurmd, slurmctld, munged.
    for ((i = ${#STARTED_NAMES[@]} - 1; i >= 0; i--)); do
        name=${STARTED_NAMES[i]}
        pidfile=${STARTED_PIDFILES[i]}
        pid=${STARTED_PIDS[i]:-}
        [[ -z $pid && -r $pidfile ]] && pid=$(head -n1 "$pidfile" 2>/dev/null)
        if [[ -z $pid ]]; then
            say "$name: no pid file ($pidfile), nothing to stop"
        elif is_ours "$pid" "$name"; then
            stop_pid "$name" "$pid"
        else
            say "$name (pid $pid from $pidfile) had already exited"
        fi
        rm -f "$pidfile"
    done

    # slurmstepd processes forked by our slurmd carry our SLURM_CONF.
    for pid in $(pgrep -x slurmstepd 2>/dev/null); do
        is_ours "$pid" slurmstepd && stop_pid "slurmstepd (left by our slurmd)" "$pid"
    done

    # The daemons are children of init, which reaps them; give it up to 5 s so
    # that no <defunct> entry is left in 'ps' when we return.
    for ((i = 0; i < 50; i++)); do
        n=0
        for pid in "${STOPPED[@]}"; do [[ -e /proc/$pid ]] && n=1; done
        (( n )) || break
        sleep 0.1
    done

    if [[ -s $DIR/shims.log ]]; then
        n=$(( $(wc -l <"$DIR/shims.log") - SHIMLOG_SKIP ))
        (( n > 0 )) && say "note: the sacctmgr shim (workflow/slurm/bin/sacctmgr) was used $n time(s) in this run; see $DIR/shims.log"
    fi
    (( JOBCOMP_READY )) && print_jobcomp
    say "exit status $rc"
    exit "$rc"
}

on_signal() {        # on_signal NAME NUMBER
    say "got SIG$1"
    exit $((128 + $2))   # the EXIT trap stops COMMAND, the jobs and the daemons
}

trap cleanup EXIT
trap 'on_signal INT 2' INT
trap 'on_signal TERM 15' TERM
trap 'on_signal HUP 1' HUP

# --------------------------------------------------------- preconditions ----
for tool in munged slurmctld slurmd sinfo squeue scontrol scancel; do
    command -v "$tool" >/dev/null 2>&1 || skip "'$tool' not found on PATH (packages munge, slurm-wlm, slurm-client)"
done
(( EUID == 0 )) || skip "must run as root (slurmd launches jobs and SlurmUser=root); running as uid $EUID"

case $DIR in
    *[[:space:]]*|*=*|*'#'*) say "DIR must not contain whitespace, '=' or '#': '$DIR'"; exit 2 ;;
esac
if [[ ! -d $DIR ]]; then
    mkdir -p "$DIR"
    chmod 0755 "$DIR"
fi
DIR=$(cd "$DIR" && pwd -P)
CONF=$DIR/etc/slurm.conf
SOCK=$DIR/munge/munge.socket.2
# munged needs o+x on the socket directory and every directory above it.
if [[ $(stat -c %A "$DIR") != *[xt] ]]; then
    say "note: chmod o+x $DIR (munged requires it on the socket's directories)"
    chmod o+x "$DIR"
fi
# A unix socket path is limited to 108 bytes (slurmd's sockets live in the spool dir).
(( ${#DIR} <= 80 )) || skip "DIR path too long for unix sockets (${#DIR} > 80 characters): $DIR"

# One run per DIR at a time: hold a lock for our whole lifetime.  The daemons
# are started with fd 9 closed so a leaked daemon never holds it.
if command -v flock >/dev/null 2>&1; then
    exec 9>"$DIR/lock"
    flock -n 9 || skip "$DIR is in use by another $PROG run (lock $DIR/lock is held)"
fi

mkdir -p "$DIR"/{etc,munge,log,run,state,spool}
chmod 0755 "$DIR"/{etc,munge,log,run,spool}
chmod 0700 "$DIR/state"
for f in "$DIR"/log/*.log; do               # keep the previous run's logs as *.log.prev
    [[ -e $f ]] && mv -f "$f" "$f.prev"
done

# Daemons left running by an earlier run that was SIGKILLed (the lock proves
# that run is gone).  They are ours: right name and our SLURM_CONF.
for pair in slurmd:run/slurmd.pid slurmctld:run/slurmctld.pid munged:run/munged.pid; do
    name=${pair%%:*}
    pidfile=$DIR/${pair#*:}
    [[ -r $pidfile ]] || continue
    pid=$(head -n1 "$pidfile" 2>/dev/null || true)
    if is_ours "$pid" "$name"; then
        say "stopping $name (pid $pid) left behind by an earlier run on $DIR"
        stop_pid "$name" "$pid"
    fi
    rm -f "$pidfile"
done

# ------------------------------------------------------------ free ports ----
port_busy() {
    if command -v ss >/dev/null 2>&1; then
        [[ -n $(ss -Hltn "( sport = :$1 )" 2>/dev/null) ]]
    else
        (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
    fi
}
base=${LOCAL_CLUSTER_PORT:-16817}
CTLD_PORT=
for ((k = 0; k < 20; k++)); do
    p=$((base + 2 * k))
    if ! port_busy "$p" && ! port_busy "$((p + 1))"; then
        CTLD_PORT=$p
        break
    fi
done
[[ -n $CTLD_PORT ]] || skip "no free TCP port pair found in $base..$((base + 39))"
SLURMD_PORT=$((CTLD_PORT + 1))

# ---------------------------------------------------------------- config ----
HOST=$(hostname -s)
nodeline=$(env -u SLURM_CONF slurmd -C 2>/dev/null | head -n1 || true)
[[ $nodeline == NodeName=* ]] || skip "'slurmd -C' printed no node line: '$nodeline'"
mem=$(sed -nE 's/.*RealMemory=([0-9]+).*/\1/p' <<<"$nodeline")
cpus=$(sed -nE 's/.*CPUs=([0-9]+).*/\1/p' <<<"$nodeline")
[[ -n $mem && -n $cpus ]] || skip "cannot read CPUs/RealMemory from 'slurmd -C': '$nodeline'"
mem=$((mem * 95 / 100))          # slurmd drains a node that has less than configured
defmem=$((mem / cpus)); (( defmem > 1024 )) && defmem=1024
nodeline=$(sed -E "s/^NodeName=[^ ]*/NodeName=$HOST/; s/RealMemory=[0-9]+/RealMemory=$mem/" <<<"$nodeline")

: >"$DIR/etc/plugstack.conf"     # no SPANK plugins from /etc/slurm
cat >"$CONF" <<EOF
# Generated by workflow/slurm/local_cluster.sh: a throw-away one-node cluster.
ClusterName=local
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
PlugStackConfig=$DIR/etc/plugstack.conf
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
DefMemPerCPU=$defmem
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.txt
MpiDefault=none
MailProg=/bin/true
# completed jobs stay visible to 'scontrol show job' (snakemake polls it) for 10 min
MinJobAge=600
KillWait=5
$nodeline NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

# Everything below, COMMAND included, talks to this cluster only.
while read -r v; do unset "$v"; done < <(compgen -e | grep -E '^SLURM_' || true)
export SLURM_CONF=$CONF
[[ -s $DIR/jobcomp.txt ]] && JOBCOMP_SKIP=$(wc -l <"$DIR/jobcomp.txt")
[[ -s $DIR/shims.log ]] && SHIMLOG_SKIP=$(wc -l <"$DIR/shims.log")
JOBCOMP_READY=1

# ---------------------------------------------------------------- daemons ----
# wait_pidfile NAME PIDFILE LOG: record the daemon's pid once it is alive.
wait_pidfile() {
    local name=$1 pidfile=$2 log=$3 pid i
    for ((i = 0; i < 100; i++)); do
        pid=$(head -n1 "$pidfile" 2>/dev/null || true)
        if [[ -n $pid ]] && is_ours "$pid" "$name"; then
            STARTED_PIDS+=("$pid")
            return 0
        fi
        sleep 0.1
    done
    skip "$name did not come up (no live pid in $pidfile after 10 s)" "$log"
}

# munged: own key, socket, pid, log and seed file.
if [[ ! -s $DIR/munge/munge.key ]]; then
    rm -f "$DIR/munge/munge.key"
    if command -v mungekey >/dev/null 2>&1; then
        mungekey --create --bits=1024 --keyfile="$DIR/munge/munge.key" 2>/dev/null ||
            skip "mungekey could not create $DIR/munge/munge.key"
    else
        dd if=/dev/urandom of="$DIR/munge/munge.key" bs=128 count=1 status=none
    fi
fi
chown 0:0 "$DIR/munge/munge.key"
chmod 0400 "$DIR/munge/munge.key"
rm -f "$DIR/run/munged.pid"
STARTED_NAMES+=(munged); STARTED_PIDFILES+=("$DIR/run/munged.pid")
munged --key-file="$DIR/munge/munge.key" --socket="$SOCK" \
       --pid-file="$DIR/run/munged.pid" --log-file="$DIR/log/munged.log" \
       --seed-file="$DIR/munge/munged.seed" 9>&- 2>>"$DIR/log/munged.log" ||
    skip "munged failed to start" "$DIR/log/munged.log"
wait_pidfile munged "$DIR/run/munged.pid" "$DIR/log/munged.log"
if command -v munge >/dev/null 2>&1 && command -v unmunge >/dev/null 2>&1; then
    munge -n -S "$SOCK" 2>/dev/null | unmunge -S "$SOCK" >/dev/null 2>&1 ||
        skip "munged is running but a munge/unmunge round trip on $SOCK failed" "$DIR/log/munged.log"
fi

# slurmctld (-c: start from an empty state, every run is a fresh cluster).
rm -f "$DIR/run/slurmctld.pid"
STARTED_NAMES+=(slurmctld); STARTED_PIDFILES+=("$DIR/run/slurmctld.pid")
slurmctld -c -f "$CONF" 9>&- 2>>"$DIR/log/slurmctld.log" ||
    skip "slurmctld failed to start" "$DIR/log/slurmctld.log"
wait_pidfile slurmctld "$DIR/run/slurmctld.pid" "$DIR/log/slurmctld.log"

rm -f "$DIR/run/slurmd.pid"
STARTED_NAMES+=(slurmd); STARTED_PIDFILES+=("$DIR/run/slurmd.pid")
slurmd -f "$CONF" 9>&- 2>>"$DIR/log/slurmd.log" ||
    skip "slurmd failed to start" "$DIR/log/slurmd.log"
wait_pidfile slurmd "$DIR/run/slurmd.pid" "$DIR/log/slurmd.log"

# Wait until the node is idle.
timeout_s=${LOCAL_CLUSTER_TIMEOUT:-30}
state=
for ((i = 0; i < timeout_s * 2; i++)); do
    for j in 0 1 2; do
        is_ours "${STARTED_PIDS[j]}" "${STARTED_NAMES[j]}" ||
            skip "${STARTED_NAMES[j]} (pid ${STARTED_PIDS[j]}) exited during start-up" \
                 "$DIR/log/${STARTED_NAMES[j]}.log"
    done
    state=$(sinfo -h -o %T 2>/dev/null || true)
    [[ $state == idle ]] && break
    sleep 0.5
done
[[ $state == idle ]] ||
    skip "node $HOST not idle after ${timeout_s} s (sinfo says '${state:-nothing}')" "$DIR/log/slurmd.log"

say "cluster 'local' is up: SLURM_CONF=$CONF, slurmctld port $CTLD_PORT, slurmd port $SLURMD_PORT," \
    "pids munged=${STARTED_PIDS[0]} slurmctld=${STARTED_PIDS[1]} slurmd=${STARTED_PIDS[2]}"
sinfo 2>&1 | sed 's/^/  /' >&2 || true

# ---------------------------------------------------------------- COMMAND ----
if [[ -z ${USER:-} ]]; then
    USER=$(id -un)
    export USER
    say "note: USER was unset, exported USER=$USER (snakemake --slurm reads it)"
fi
# No slurmdbd here, so sacctmgr cannot work; the shim answers the one query
# snakemake --slurm makes when slurm_account is given.  LOCAL_CLUSTER_SHIMS=0 disables it.
if [[ ${LOCAL_CLUSTER_SHIMS:-1} != 0 && -x $HERE/bin/sacctmgr ]]; then
    export PATH=$HERE/bin:$PATH LOCAL_CLUSTER_DIR=$DIR
    say "note: $HERE/bin is first on PATH: its 'sacctmgr' shim lists account(s) '${LOCAL_CLUSTER_ACCOUNTS:-none}' (there is no slurmdbd)"
fi

say "running: $*"
set +e
"$@" <&0 9>&- &
CMD_PID=$!
wait "$CMD_PID"
rc=$?
CMD_PID=
set -e
say "COMMAND exited with status $rc"
exit "$rc"
