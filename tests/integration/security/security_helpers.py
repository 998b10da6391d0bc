"""What the security tests share: keys for a scenario (deploy/swarm keys), a
secure swarm in the background, the rogue participant (visform-rogue), and
bad credentials made from good ones (expired, foreign CA, re-signed)."""
import datetime
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import domain_spread  # noqa: E402,F401
from swarm_helpers import Checks, load_json, skip_unless_built, wait_running  # noqa: E402,F401

SRC = os.environ.get("VISFORM_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(HERE))))
BIN = os.environ.get("VISFORM_BINARY_DIR", os.path.join(SRC, "build"))
SWARM = os.path.join(SRC, "deploy", "swarm")
ROGUE = os.path.join(BIN, "tests", "visform-rogue")
# robot 3 leads, robots 1 and 2 follow it: robot 1 has a vision identity.
TRIO = os.path.join(SRC, "tests", "integration", "scenarios", "secure_trio.yaml")
sys.path.insert(0, os.path.join(SRC, "deploy", "lib"))
from visform_swarm import security  # noqa: E402

PROGRAMS = ("visform-world", "visform-controller", "visform-audit", "visform-permissions", "visform-scenario-info")


def not_built():
    missing = [p for p in PROGRAMS if not os.access(os.path.join(BIN, "bin", p), os.X_OK)]
    if not os.access(ROGUE, os.X_OK):
        missing.append("tests/visform-rogue")
    return missing


def ready_with_vision():
    """None when the secure swarm with vision services can run here, else the
    exit code to return (77, or under CI=true a failure)."""
    from swarm_helpers import skip
    missing = not_built()
    if missing:
        return skip(" / ".join(missing) + " not built")
    return skip_unless_built(os.path.join(BIN, "bin"), "visform-vision")


def keys(scenario, out, protection="sign"):
    r = subprocess.run([SWARM, "keys", scenario, "--out", out, "--build", BIN, "--protection", protection],
                       capture_output=True, text=True, timeout=120)
    print(r.stdout.strip(), r.stderr.strip())
    if r.returncode != 0:
        raise RuntimeError(f"swarm keys failed ({r.returncode}): {r.stderr}")
    return out


def up(scenario, out, keys_dir, extra=(), state=None):
    env = dict(os.environ, VISFORM_SWARM_STATE=state or out + ".state")
    cmd = [SWARM, "up", scenario, "--build", BIN, "--out", out, "--no-plots", "--grace", "5", "--timeout", "150"]
    cmd += (["--secure", keys_dir] if keys_dir else []) + list(extra)
    print("$", " ".join(cmd), flush=True)
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)


def finish(p, timeout=170):
    try:
        log, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        log, _ = p.communicate()
    print(log.strip())
    return log


def rogue(*args, wait=True, env=None, prefix=()):
    cmd = list(prefix) + [ROGUE] + list(args)
    print("$", " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    return rogue_result(p) if wait else p


def rogue_result(p, timeout=120):
    out, err = p.communicate(timeout=timeout)
    lines = [line for line in out.splitlines() if line.startswith("{")]
    if not lines:
        print(f"rogue printed no result (exit {p.returncode}); stderr: {err[-2000:]}")
        return {}
    r = json.loads(lines[-1])
    print("rogue:", json.dumps(r))
    return r


def samples(result, kind="readers"):
    return sum(e.get("samples", 0) for e in result.get(kind, []))


# --- bad credentials, made from a good keys folder ------------------------------

def _now():
    return datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)


def copy_identity(keys_dir, name, dest):
    shutil.copytree(os.path.join(keys_dir, name), dest)
    return dest


def expired(keys_dir, name, dest):
    """`name`'s folder with a certificate from the swarm's own identity CA that expired yesterday."""
    d = copy_identity(keys_dir, name, dest)
    ca = os.path.join(keys_dir, "ca")
    issuer = security.Issuer(os.path.join(ca, "identity_ca.pem"), os.path.join(ca, "identity_ca.key"),
                             os.path.join(dest + ".issuer"))
    nb, na = _now() - datetime.timedelta(days=30), _now() - datetime.timedelta(days=1)
    subj = issuer.issue(name, d, nb, na)
    assert subj == security.subject(os.path.join(keys_dir, name, "cert.pem"))
    return d


def foreign(keys_dir, name, dest, build):
    """A complete identity for `name` from a CA of its own (a foreign CA), with
    permissions it signed itself: consistent in itself, unknown to the swarm."""
    ca = dest + ".ca"
    os.makedirs(ca)
    id_ca = security.make_ca(ca, "identity_ca", "foreign identity CA", 30)
    perm_ca = security.make_ca(ca, "permissions_ca", "foreign permissions CA", 30)
    tool = security.permissions_tool(build)
    gov = os.path.join(ca, "governance.xml")
    with open(gov, "w") as f:
        f.write(security.run_tool(tool, "governance", "--protection", "sign"))
    security.smime_sign(gov, os.path.join(ca, "governance.p7s"), *perm_ca)
    issuer = security.Issuer(*id_ca, os.path.join(ca, "issued"))
    return security.write_process(None, name, ca, issuer, perm_ca, tool, _now() - datetime.timedelta(minutes=1),
                                  _now() + datetime.timedelta(days=1), dest=dest)


def resigned(keys_dir, name, dest, build):
    """`name`'s good certificate and key, with permissions to everything (the
    world's grant) re-signed by a self-made permissions CA, which the folder
    then trusts in place of the swarm's."""
    d = copy_identity(keys_dir, name, dest)
    ca = dest + ".ca"
    os.makedirs(ca)
    perm_ca = security.make_ca(ca, "permissions_ca", "self-made permissions CA", 30)
    tool = security.permissions_tool(build)
    subj = security.subject(os.path.join(d, "cert.pem"))
    xml = os.path.join(d, "permissions.xml")
    text = security.run_tool(tool, "permissions", "--name", "world", "--subject", subj, "--not-before",
                             security.iso(_now() - datetime.timedelta(minutes=1)), "--not-after",
                             security.iso(_now() + datetime.timedelta(days=1)))
    with open(xml, "w") as f:
        f.write(text)
    security.smime_sign(xml, os.path.join(d, "permissions.p7s"), *perm_ca)
    gov = os.path.join(ca, "governance.xml")
    with open(gov, "w") as f:
        f.write(security.run_tool(tool, "governance", "--protection", "sign"))
    security.smime_sign(gov, os.path.join(d, "governance.p7s"), *perm_ca)
    shutil.copyfile(perm_ca[0], os.path.join(d, "permissions_ca.pem"))
    return d


def startup_failed(run_dir):
    """The world gave up waiting for some service: in Fast DDS 2.9 a pair can end
    authenticated without each other's crypto tokens (docs/security.md)."""
    try:
        with open(os.path.join(run_dir, "logs", "world.log")) as f:
            return "services not up within" in f.read()
    except OSError:
        return False


def secure_swarm(tmp, check, tries, scenario=TRIO, measure="oracle"):
    """Keys for `scenario`, a secure swarm of it, and `tries(keys_dir)` run while
    the world is running; then the run's checks: the world ended 0, the audit
    is clean, every follower settled. A start-up that met the 2.9 key-exchange
    race is said and tried once more. Returns (tries' result, audit.json)."""
    k = keys(scenario, os.path.join(tmp, "keys"))
    for attempt in (1, 2):
        run_dir = os.path.join(tmp, f"run{attempt}")
        p = up(scenario, run_dir, k, ["--measure", measure])
        result = None
        try:
            running = wait_running(run_dir, p, 1.0, timeout=90)
            if running:
                result = tries(k)
        finally:
            log = finish(p)
        if running or attempt == 2 or not startup_failed(run_dir):
            break
        print("NOTE: the world's start-up check failed (Fast DDS 2.9 key-exchange race); starting once more")
    check(running, f"the secure swarm runs (world status running, t > 1 s; attempt {attempt})")
    check(p.returncode == 0, f"the swarm ends done (exit {p.returncode})")
    check("secure (sign)" in log, "the summary line says secure (sign)")
    audit = load_json(os.path.join(run_dir, "audit.json")) if os.path.exists(os.path.join(run_dir, "audit.json")) else {}
    check(audit.get("clean") is True, f"the audit is clean ({len(audit.get('violations', []))} violations)")
    summary = load_json(os.path.join(run_dir, "summary.json")) if os.path.exists(os.path.join(run_dir, "summary.json")) else {}
    settle = {f["id"]: f.get("settle_time_s") for f in summary.get("followers", [])}
    check(settle and all(isinstance(s, (int, float)) for s in settle.values()),
          f"the swarm is undisturbed: every follower settled ({settle})")
    return result or ({} if tries is None else None), audit
