"""Fast DDS shared-memory files that no process uses any more.

A Fast DDS participant keeps its shared-memory transport in /dev/shm: its
segment (fastrtps_<id>, with a lock file fastrtps_<id>_el), the ports it
listens on (fastrtps_port<N>) and their semaphores (sem.fastrtps_*). A
process killed with SIGKILL outside the launcher leaves them behind;
`fastdds shm clean` removes only the ports it can tell are zombies (it
counted none of 618 such files once), and the next swarm in the same domain
then declared robots dead at t = 0 (deploy/swarm.md). Every live user of
such a file has it mapped or open, so a file that no process maps or has
open is garbage. Only files owned by the caller are touched; processes
whose /proc entries cannot be read are someone else's and cannot open them
unless they share the caller's files, which a stopped swarm's do not.
"""
import os

PREFIXES = ("fastrtps_", "sem.fastrtps_", "fast_datasharing_")


def _used(shm_dir):
    """Base names of the files under shm_dir that some readable process maps or has open."""
    used = set()
    prefix = shm_dir.rstrip("/") + "/"
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/maps") as f:
                for line in f:
                    i = line.find(prefix)
                    if i >= 0:
                        used.add(line[i + len(prefix):].split()[0])
            fds = f"/proc/{pid}/fd"
            for fd in os.listdir(fds):
                try:
                    target = os.readlink(os.path.join(fds, fd))
                except OSError:
                    continue
                if target.startswith(prefix):
                    used.add(target[len(prefix):].split()[0])
        except OSError:  # gone, or not ours to read
            continue
    return used


def stale_files(shm_dir="/dev/shm"):
    """Fast DDS files in shm_dir owned by us that no process maps or has open."""
    try:
        names = [n for n in os.listdir(shm_dir) if n.startswith(PREFIXES)]
    except OSError:
        return []
    if not names:
        return []
    used = _used(shm_dir)
    me = os.geteuid()
    out = []
    for n in sorted(names):
        path = os.path.join(shm_dir, n)
        try:
            st = os.lstat(path)
        except OSError:
            continue
        if st.st_uid == me and n not in used:
            out.append(path)
    return out


def remove_stale(say, shm_dir="/dev/shm"):
    """Removes stale_files(); says how many. Returns the paths removed."""
    removed = []
    for path in stale_files(shm_dir):
        try:
            os.unlink(path)
            removed.append(path)
        except OSError:
            pass
    if removed:
        say(f"removed {len(removed)} stale Fast DDS shared-memory files from {shm_dir} "
            f"(no process had them open: left by killed Fast DDS processes)")
    return removed
