"""Secure mode (docs/security.md): `swarm keys` makes the DDS Security files of
a scenario's processes with openssl, `swarm up --secure DIR` checks them before
anything starts and hands each process its own folder (VISFORM_DDS_SECURITY).

Layout of DIR:
  keys.json                 scenario, protection, participants, validity
  ca/identity_ca.{pem,key}  signs every process's certificate
  ca/permissions_ca.{pem,key} signs governance and permissions
  ca/governance.{xml,p7s}
  <name>/                   one folder per process ("world", "audit", "robot2/vision"):
    identity_ca.pem permissions_ca.pem governance.p7s   copies of the swarm's
    cert.pem key.pem permissions.xml permissions.p7s    its own

The permissions XML comes from `visform-permissions` (libs/dds accessGrant, the
rule the isolation audit applies); this module only signs and checks.
"""
import datetime
import json
import os
import re
import shutil
import subprocess
import tempfile

from .errors import UsageError

PROTECTIONS = ("sign", "encrypt")
PROCESS_FILES = ("identity_ca.pem", "permissions_ca.pem", "governance.p7s", "cert.pem", "key.pem", "permissions.p7s")
ORG = "visform"
# Between two processes' starts in a secure run (audit, world, then the
# services: start_order): each newcomer's handshakes with every peer (each
# handshake message goes to every participant in Fast DDS 2.9) are one wave,
# not all of them at once (docs/security.md).
START_GAP_S = 1.0
# A service still unmatched after this many wall seconds in which no service
# matched is started again (visform-world --startup-stall): Fast DDS 2.9 at
# times leaves a pair's handshake stalled for good; a fresh participant gets
# through (docs/security.md).
STARTUP_STALL_S = 15.0
# Initial peers on one address: participant ids 0..range-1 are probed
# (libs/dds secureDiscovery); restarted processes take fresh ids.
PEER_ID_MARGIN = 16

OPENSSL_CONFIG = """
[req]
distinguished_name = dn
prompt = no
[dn]
[v3_ca]
basicConstraints = critical,CA:TRUE
keyUsage = critical,digitalSignature,keyCertSign,cRLSign
subjectKeyIdentifier = hash
[v3_leaf]
basicConstraints = CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
[ca]
default_ca = visform_ca
[visform_ca]
dir = {dir}
database = {dir}/index.txt
new_certs_dir = {dir}
serial = {dir}/serial
default_md = sha256
policy = any_dn
unique_subject = no
preserve = yes
[any_dn]
commonName = supplied
organizationName = optional
"""


def participant_names(info, audit=True):
    """The processes of a scenario that need an identity, in start order."""
    names = ["audit"] if audit else []
    for k in info.robots:
        if k in info.watchers:
            names.append(f"robot{k}/vision")
        names.append(f"robot{k}/controller")
    return names + ["world"]


def openssl(*args, input=None):
    try:
        r = subprocess.run(["openssl", *args], capture_output=True, input=input, timeout=60)
    except FileNotFoundError:
        raise UsageError("openssl not found (scripts/setup installs it)")
    return r


def must(r, what):
    if r.returncode != 0:
        raise UsageError(f"{what}: openssl: {r.stderr.decode(errors='replace').strip().splitlines()[-1:]}")
    return r.stdout


def utc(t):
    return t.astimezone(datetime.timezone.utc)


class Issuer:
    """A CA on disk that signs certificates (`openssl ca`, so validity can start in the past)."""

    def __init__(self, cert, key, work):
        self.cert, self.key, self.work = cert, key, work
        os.makedirs(work, exist_ok=True)
        open(os.path.join(work, "index.txt"), "a").close()
        if not os.path.exists(os.path.join(work, "serial")):
            with open(os.path.join(work, "serial"), "w") as f:
                # positive, an even number of hex digits (openssl wants both)
                f.write(f"{(int.from_bytes(os.urandom(8), 'big') >> 2) | 1:016X}\n")
        self.config = os.path.join(work, "openssl.cnf")
        with open(self.config, "w") as f:
            f.write(OPENSSL_CONFIG.format(dir=work))

    def issue(self, cn, out_dir, not_before, not_after):
        """key.pem and cert.pem (CN=<cn>, O=visform) in out_dir; returns the RFC 2253 subject."""
        key, cert, csr = (os.path.join(out_dir, n) for n in ("key.pem", "cert.pem", "cert.csr"))
        must(openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key), key)
        os.chmod(key, 0o600)
        must(openssl("req", "-new", "-config", self.config, "-key", key, "-subj", subject_arg(cn), "-out", csr), csr)
        must(openssl("ca", "-batch", "-config", self.config, "-cert", self.cert, "-keyfile", self.key, "-in", csr,
                     "-out", cert, "-notext", "-extensions", "v3_leaf", "-extfile", self.config,
                     "-startdate", not_before.strftime("%Y%m%d%H%M%SZ"),
                     "-enddate", not_after.strftime("%Y%m%d%H%M%SZ")), cert)
        os.remove(csr)
        return subject(cert)


def subject_arg(cn):
    return f"/O={ORG}/CN=" + cn.replace("/", "\\/")


def subject(cert):
    out = must(openssl("x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"), cert).decode().strip()
    return out[len("subject="):] if out.startswith("subject=") else out


def make_ca(out_dir, stem, cn, days):
    key, cert = os.path.join(out_dir, stem + ".key"), os.path.join(out_dir, stem + ".pem")
    must(openssl("ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", key), key)
    os.chmod(key, 0o600)
    with tempfile.NamedTemporaryFile("w", suffix=".cnf") as cfg:
        cfg.write(OPENSSL_CONFIG.format(dir=out_dir))
        cfg.flush()
        must(openssl("req", "-new", "-x509", "-config", cfg.name, "-extensions", "v3_ca", "-key", key,
                     "-subj", subject_arg(cn), "-days", str(days), "-out", cert), cert)
    return cert, key


def smime_sign(xml_path, out, ca_cert, ca_key):
    must(openssl("smime", "-sign", "-text", "-in", xml_path, "-out", out, "-signer", ca_cert, "-inkey", ca_key), out)


def permissions_tool(build):
    tool = os.path.join(build, "bin", "visform-permissions")
    if not os.access(tool, os.X_OK):
        raise UsageError(f"{tool} not found: build it (cmake --build {build} --target visform-permissions)")
    return tool


def run_tool(tool, *args):
    r = subprocess.run([tool, *args], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        raise UsageError((r.stderr or r.stdout).strip() or f"{tool}: exit code {r.returncode}")
    return r.stdout


def iso(t):
    return utc(t).strftime("%Y-%m-%dT%H:%M:%S")


def write_process(out, name, ca_dir, issuer, perm_ca, tool, not_before, not_after, dest=None):
    """One process's folder (out/name, or dest); its certificate's validity is [not_before, not_after]."""
    d = dest or os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    subj = issuer.issue(name, d, not_before, not_after)
    xml = os.path.join(d, "permissions.xml")
    with open(xml, "w") as f:
        f.write(run_tool(tool, "permissions", "--name", name, "--subject", subj,
                         "--not-before", iso(not_before), "--not-after", iso(not_after)))
    smime_sign(xml, os.path.join(d, "permissions.p7s"), *perm_ca)
    for f in ("identity_ca.pem", "permissions_ca.pem", "governance.p7s"):
        shutil.copyfile(os.path.join(ca_dir, f), os.path.join(d, f))
    return d


def make_keys(info, out, build, protection="sign", days=365, audit=True):
    """Every file of secure mode for the scenario's processes; returns the manifest."""
    if protection not in PROTECTIONS:
        raise UsageError(f"--protection {protection}: want sign or encrypt")
    tool = permissions_tool(build)
    ca_dir = os.path.join(out, "ca")
    os.makedirs(ca_dir, exist_ok=True)
    now = utc(datetime.datetime.now(datetime.timezone.utc)).replace(microsecond=0)
    # A minute back: a clock a little behind on another host still accepts them.
    not_before, not_after = now - datetime.timedelta(minutes=1), now + datetime.timedelta(days=days)
    id_ca = make_ca(ca_dir, "identity_ca", f"{info.name} identity CA", days + 1)
    perm_ca = make_ca(ca_dir, "permissions_ca", f"{info.name} permissions CA", days + 1)
    gov = os.path.join(ca_dir, "governance.xml")
    with open(gov, "w") as f:
        f.write(run_tool(tool, "governance", "--protection", protection))
    smime_sign(gov, os.path.join(ca_dir, "governance.p7s"), *perm_ca)
    issuer = Issuer(*id_ca, os.path.join(ca_dir, "issued"))
    names = participant_names(info, audit=audit)
    for name in names:
        write_process(out, name, ca_dir, issuer, perm_ca, tool, not_before, not_after)
    manifest = {"scenario": info.name, "protection": protection, "participants": names,
                "created_utc": now.isoformat(), "not_after_utc": not_after.isoformat()}
    with open(os.path.join(out, "keys.json"), "w") as f:
        json.dump(manifest, f, indent=2)
        f.write("\n")
    return manifest


# --- checks before a secure run --------------------------------------------------

def _end_date(cert):
    out = openssl("x509", "-in", cert, "-noout", "-enddate").stdout.decode().strip()
    return out.split("=", 1)[-1]


def check_cert(cert, ca, ca_name):
    if openssl("x509", "-in", cert, "-noout").returncode != 0:
        raise UsageError(f"{cert}: not a PEM certificate")
    if openssl("x509", "-in", cert, "-noout", "-checkend", "0").returncode != 0:
        raise UsageError(f"{cert}: expired on {_end_date(cert)}")
    r = openssl("verify", "-CAfile", ca, cert)
    if r.returncode != 0:
        why = r.stderr.decode(errors="replace") + r.stdout.decode(errors="replace")
        if "not yet valid" in why:
            raise UsageError(f"{cert}: not valid yet")
        raise UsageError(f"{cert}: not issued by the swarm's {ca_name} {ca} (a foreign CA?)")


def signed_content(p7s, ca, what):
    """The document inside an S/MIME file, if `ca` signed it; else a UsageError naming the file."""
    r = openssl("smime", "-verify", "-in", p7s, "-CAfile", ca, "-purpose", "any")
    if r.returncode != 0:
        raise UsageError(f"{p7s}: {what} not signed by the swarm's permissions CA {ca}")
    return r.stdout.decode(errors="replace")


def same_file(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def check_keys(keys_dir, names, now=None):
    """Every file a secure run of `names` needs, checked before anything starts:
    present, the swarm's CAs (DIR/ca), unexpired, signed by them, key matching
    certificate, permissions naming the certificate's subject. Returns the manifest."""
    now = now or datetime.datetime.now(datetime.timezone.utc)
    if not os.path.isdir(keys_dir):
        raise UsageError(f"--secure {keys_dir}: no such folder (make it with: deploy/swarm keys <scenario> --out DIR)")
    manifest_path = os.path.join(keys_dir, "keys.json")
    try:
        with open(manifest_path) as f:
            manifest = json.load(f)
    except OSError:
        raise UsageError(f"{manifest_path}: missing (make the folder with: deploy/swarm keys <scenario> --out DIR)")
    except ValueError as e:
        raise UsageError(f"{manifest_path}: not JSON: {e}")
    ca_dir = os.path.join(keys_dir, "ca")
    id_ca, perm_ca = os.path.join(ca_dir, "identity_ca.pem"), os.path.join(ca_dir, "permissions_ca.pem")
    for ca in (id_ca, perm_ca):
        if not os.path.isfile(ca):
            raise UsageError(f"{ca}: missing")
        if openssl("x509", "-in", ca, "-noout", "-checkend", "0").returncode != 0:
            raise UsageError(f"{ca}: expired on {_end_date(ca)}")
    gov = os.path.join(ca_dir, "governance.p7s")
    if not os.path.isfile(gov):
        raise UsageError(f"{gov}: missing")
    signed_content(gov, perm_ca, "governance")
    for name in names:
        d = os.path.join(keys_dir, name)
        for f in PROCESS_FILES:
            if not os.path.isfile(os.path.join(d, f)):
                raise UsageError(f"{os.path.join(d, f)}: missing (no identity for {name}; "
                                 f"were the keys made for this scenario?)")
        for f, ca in (("identity_ca.pem", id_ca), ("permissions_ca.pem", perm_ca), ("governance.p7s", gov)):
            if not same_file(os.path.join(d, f), ca):
                raise UsageError(f"{os.path.join(d, f)}: not the swarm's {os.path.relpath(ca, keys_dir)} (a foreign CA?)")
        cert, key = os.path.join(d, "cert.pem"), os.path.join(d, "key.pem")
        check_cert(cert, id_ca, "identity CA")
        pub_cert = openssl("x509", "-in", cert, "-noout", "-pubkey").stdout
        pub_key = openssl("pkey", "-in", key, "-pubout").stdout
        if not pub_key or pub_cert != pub_key:
            raise UsageError(f"{key}: not the private key of {cert}")
        perm = os.path.join(d, "permissions.p7s")
        doc = signed_content(perm, perm_ca, "permissions")
        subj = subject(cert)
        m = re.search(r"<subject_name>(.*?)</subject_name>", doc)
        if not m or m.group(1) != subj:
            raise UsageError(f"{perm}: grants '{m.group(1) if m else '?'}', not this certificate's subject '{subj}'")
        m = re.search(r"<not_after>(.*?)</not_after>", doc)
        if m:
            try:
                end = datetime.datetime.strptime(m.group(1), "%Y-%m-%dT%H:%M:%S").replace(tzinfo=datetime.timezone.utc)
            except ValueError:
                raise UsageError(f"{perm}: not_after '{m.group(1)}' is not YYYY-MM-DDThh:mm:ss")
            if end < now:
                raise UsageError(f"{perm}: permissions expired on {m.group(1)} UTC")
    return manifest


def label_run(run_dir, keys_dir, manifest):
    """run.json (the world's record of what was run) says secure, with which protection."""
    path = os.path.join(run_dir, "run.json")
    try:
        with open(path) as f:
            run = json.load(f)
    except (OSError, ValueError):
        return
    run["secure"] = {"keys": os.path.abspath(keys_dir), "protection": manifest.get("protection"),
                     "scenario": manifest.get("scenario")}
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(run, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def start_order(children):
    """Audit, world, then the services: each service, started START_GAP_S after
    the one before, authenticates with peers that are all up already."""
    rank = {"audit": 0, "world": 1}
    return sorted(children, key=lambda c: rank.get(c.role, 2))


def apply(children, keys_dir):
    """Each child's environment names its own folder and the initial-peer range;
    the world, started before the services, waits for them that much longer and
    has unmatched ones started again."""
    peers = str(len(children) + PEER_ID_MARGIN)
    for c in children:
        c.env = dict(c.env, VISFORM_DDS_SECURITY=os.path.abspath(os.path.join(keys_dir, c.name)))
        c.env.setdefault("VISFORM_INITIAL_PEERS_RANGE", peers)
        if c.role == "world":
            c.command += ["--startup-timeout", f"{30 + START_GAP_S * len(children):g}",
                          "--startup-stall", f"{STARTUP_STALL_S:g}"]
