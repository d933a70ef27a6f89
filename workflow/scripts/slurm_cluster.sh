#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on this machine, for testing the slurm profile.
#
#   slurm_cluster.sh start   install slurm-wlm + munge if missing, write /etc/slurm/slurm.conf,
#                            start munged, slurmctld and slurmd, wait until the node is idle
#   slurm_cluster.sh stop    stop only the daemons `start` started, restore /etc/slurm/slurm.conf
#   slurm_cluster.sh status  print what is recorded and what sinfo says
#
# Needs root (apt-get, daemons, /etc). systemd is not assumed: daemons run in the foreground
# under setsid, so the PID recorded is the daemon's own and `stop` can signal exactly it.
# Everything the daemons write (spool, state, logs, pid files) lives in the state dir, so the
# only change outside it is /etc/slurm/slurm.conf (backed up and restored) and, if it was
# missing, the munge key. Packages that `start` installed stay installed.
#
# If a cluster already answers (sinfo shows a node idle/mixed) and it was not started by this
# script, `start` uses it and records nothing, so `stop` leaves it alone.
set -euo pipefail

STATE=${STABMARGIN_SLURM_STATE:-/tmp/stabmargin-slurm}
CONF=/etc/slurm/slurm.conf
MUNGE_KEY=/etc/munge/munge.key
MUNGE_RUN=/run/munge
WAIT_S=${STABMARGIN_SLURM_WAIT:-60}

log() { echo "slurm_cluster: $*" >&2; }
die() { log "error: $*"; exit 1; }

need_root() { [ "$(id -u)" -eq 0 ] || die "must run as root (apt-get, daemons, $CONF)"; }

node_state() {
    # The state of the first node, e.g. "idle", "mix", "down*"; empty if no controller answers.
    timeout 5 sinfo -h -N -o '%t' 2>/dev/null | head -n1 || true
}

cluster_usable() {
    case "$(node_state)" in idle | mix | alloc | comp) return 0 ;; *) return 1 ;; esac
}

# Is PID alive and running the program named $2 (guards against a recycled PID)?
pid_is() {
    local pid=$1 prog=$2
    [ -n "$pid" ] && [ -r "/proc/$pid/cmdline" ] || return 1
    tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q -- "$prog"
}

install_packages() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v sinfo >/dev/null \
        && command -v munged >/dev/null; then
        return
    fi
    log "installing slurm-wlm and munge (apt-get)"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >"$STATE/log/apt.log" 2>&1 \
        || { cat "$STATE/log/apt.log" >&2; die "apt-get install failed"; }
    echo 1 >"$STATE/installed_packages"
}

write_conf() {
    local host node_line
    host=$(hostname -s)
    # slurmd -C reports this machine's CPUs, sockets, cores, threads and RealMemory (MiB);
    # taking them verbatim means slurmctld never drains the node for "low resources".
    node_line=$(slurmd -C | head -n1 | sed "s/^NodeName=[^ ]*/NodeName=$host/")
    [[ $node_line == NodeName=* ]] || die "unexpected 'slurmd -C' output: $node_line"

    mkdir -p /etc/slurm
    if [ -e "$CONF" ] && [ ! -e "$STATE/slurm.conf.orig" ] && [ ! -e "$STATE/conf_created" ]; then
        cp -p "$CONF" "$STATE/slurm.conf.orig"
    elif [ ! -e "$CONF" ]; then
        touch "$STATE/conf_created"
    fi
    cat >"$CONF" <<EOF
# Written by stabmargin workflow/scripts/slurm_cluster.sh (test cluster; restored on stop).
ClusterName=stabmargin
SlurmctldHost=$host
# root runs everything: a test cluster on one machine, no shared users to protect.
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
# No cgroups in containers: track processes by the /proc tree, bind no tasks.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
# CPUs (not cores) and memory are consumable, so two 1-CPU jobs share a 2-CPU node.
SelectTypeParameters=CR_CPU_Memory
DefMemPerCPU=1000
SchedulerType=sched/backfill
# No slurmdbd: sacct does not work, Snakemake's slurm executor must poll with squeue.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# No mail on a test cluster (the default MailProg is not installed).
MailProg=/bin/true
# A node that comes back after a restart is usable at once.
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=10
# squeue (our status command) forgets finished jobs after MinJobAge; the slurm executor wants
# >= 3x its first status-check delay, so keep Slurm's default of 300 s.
MinJobAge=300
$node_line State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start_daemon() {  # name, command...: run in the foreground in its own session, record the PID
    local name=$1; shift
    # 9>&-: the daemon must not inherit the start/stop lock, or it would hold it for its life.
    setsid "$@" </dev/null >>"$STATE/log/$name.out" 2>&1 9>&- &
    echo $! >"$STATE/$name.started"
    log "started $name (pid $!)"
}

ensure_munge() {
    if [ ! -e "$MUNGE_KEY" ]; then
        log "creating $MUNGE_KEY"
        mkdir -p /etc/munge
        if command -v mungekey >/dev/null; then mungekey --create --keyfile="$MUNGE_KEY"
        else dd if=/dev/urandom of="$MUNGE_KEY" bs=1 count=1024 status=none; fi
        chown munge:munge "$MUNGE_KEY"
        chmod 0400 "$MUNGE_KEY"
        echo 1 >"$STATE/munge_key_created"
    fi
    # A munged that already answers (ours from an earlier start, or the machine's) is reused.
    if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        return
    fi
    if [ ! -d "$MUNGE_RUN" ]; then
        install -d -o munge -g munge -m 0755 "$MUNGE_RUN"
        echo 1 >"$STATE/munge_run_created"
    fi
    # munged refuses a key it does not own, so it runs as the munge user (its files in a dir it
    # owns); setpriv execs (no fork), so the recorded PID is munged's.
    install -d -o munge -g munge -m 0700 "$STATE/munge"
    start_daemon munged setpriv --reuid=munge --regid=munge --init-groups \
        /usr/sbin/munged --foreground --log-file="$STATE/munge/munged.log" \
        --pid-file="$STATE/munge/munged.pid" --seed-file="$STATE/munge/munged.seed"
    for _ in $(seq 50); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return
        sleep 0.2
    done
    cat "$STATE/log/munged.out" "$STATE/munge/munged.log" >&2 2>/dev/null || true
    die "munged did not come up"
}

cmd_start() {
    if [ ! -e "$STATE/owner" ] && command -v sinfo >/dev/null && cluster_usable; then
        log "a SLURM cluster is already up (not started here): using it, nothing recorded"
        return
    fi
    need_root
    mkdir -p "$STATE/log" "$STATE/ctld" "$STATE/slurmd"
    echo $$ >"$STATE/owner"
    install_packages
    ensure_munge
    write_conf
    if ! pid_is "$(cat "$STATE/slurmctld.started" 2>/dev/null)" slurmctld; then
        start_daemon slurmctld /usr/sbin/slurmctld -D
    fi
    if ! pid_is "$(cat "$STATE/slurmd.started" 2>/dev/null)" slurmd; then
        start_daemon slurmd /usr/sbin/slurmd -D
    fi
    local deadline=$((SECONDS + WAIT_S)) st=""
    while [ $SECONDS -lt $deadline ]; do
        st=$(node_state)
        if [ "$st" = idle ]; then
            log "node $(hostname -s) idle; partition debug ready"
            sinfo >&2
            return
        fi
        sleep 1
    done
    log "node not idle after ${WAIT_S}s (state '${st}'); logs follow"
    tail -n 30 "$STATE"/log/*.log "$STATE"/log/*.out >&2 2>/dev/null || true
    cmd_stop
    die "cluster did not come up"
}

stop_pid() {  # name, program: SIGTERM the recorded PID if it is still that program, then wait
    local name=$1 prog=$2 pid
    pid=$(cat "$STATE/$name.started" 2>/dev/null || true)
    if pid_is "$pid" "$prog"; then
        kill -TERM "$pid" 2>/dev/null || true
        for _ in $(seq 100); do pid_is "$pid" "$prog" || break; sleep 0.1; done
        if pid_is "$pid" "$prog"; then
            log "$name (pid $pid) ignored SIGTERM; SIGKILL"
            kill -KILL "$pid" 2>/dev/null || true
        fi
        log "stopped $name (pid $pid)"
    fi
    rm -f "$STATE/$name.started"
}

cmd_stop() {
    if [ ! -e "$STATE/owner" ]; then
        log "nothing recorded in $STATE: no daemons started here, nothing to stop"
        return
    fi
    need_root
    # Jobs of our own cluster would otherwise outlive slurmd in their slurmstepd.
    if pid_is "$(cat "$STATE/slurmctld.started" 2>/dev/null)" slurmctld; then
        local jobs
        jobs=$(timeout 5 squeue -h -o '%i' 2>/dev/null || true)
        if [ -n "$jobs" ]; then
            log "cancelling jobs still in the queue: $(echo $jobs)"
            # shellcheck disable=SC2086
            scancel $jobs 2>/dev/null || true
            for _ in $(seq 30); do [ -z "$(timeout 5 squeue -h -o '%i' 2>/dev/null)" ] && break; sleep 1; done
        fi
    fi
    stop_pid slurmd /usr/sbin/slurmd
    stop_pid slurmctld /usr/sbin/slurmctld
    stop_pid munged /usr/sbin/munged
    if [ -e "$STATE/slurm.conf.orig" ]; then
        cp -p "$STATE/slurm.conf.orig" "$CONF"
    elif [ -e "$STATE/conf_created" ]; then
        rm -f "$CONF"
    fi
    [ -e "$STATE/munge_key_created" ] && rm -f "$MUNGE_KEY"
    [ -e "$STATE/munge_run_created" ] && rm -rf "$MUNGE_RUN"
    if [ -n "${STABMARGIN_SLURM_KEEP_LOGS:-}" ]; then
        local keep="${STATE}.logs.$(date +%s)"
        mv "$STATE/log" "$keep"
        log "logs kept in $keep"
    fi
    rm -rf "$STATE"
}

cmd_status() {
    if [ -e "$STATE/owner" ]; then
        for name in munged slurmctld slurmd; do
            pid=$(cat "$STATE/$name.started" 2>/dev/null || true)
            if pid_is "$pid" "$name"; then echo "$name: running (pid $pid, started here)"
            elif [ -n "$pid" ]; then echo "$name: recorded pid $pid not running"
            else echo "$name: not started here"; fi
        done
    else
        echo "nothing started here ($STATE)"
    fi
    echo "node state: $(node_state || true)"
}

# One start/stop at a time per state dir (two test sessions starting at once would otherwise
# both write the config and start daemons).
lock_state() {
    mkdir -p "$(dirname "$STATE")"
    exec 9>"$STATE.lock"
    flock 9
}

case "${1:-}" in
    start) lock_state; cmd_start ;;
    stop) lock_state; cmd_stop; rm -f "$STATE.lock" ;;
    status) cmd_status ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
