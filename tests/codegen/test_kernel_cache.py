#!/usr/bin/env python3
"""The run-time kernel cache loads only this user's own code (src/codegen/kernel_cache.hpp).

Each attack places a library whose constructor touches a canary file under the exact name the cache
would load, in a cache folder another user could have written: a folder of another owner, one that
is group- or world-writable, one inside a world-writable folder, and the default folder when HOME is
unset. Each must be refused with a warning, the right values computed from a private cache (removed
after), the planted library untouched and never run. A sticky world-writable parent (as /tmp) is
accepted. And the cache keeps itself whole: a truncated library is rebuilt once with a warning
(never a SIGBUS), a library of another owner in the user's own cache is not loaded, the build folder
of a process killed during a compile is removed by a later run (one still locked by a live process,
or a minute young, is kept), and a full disk leaves nothing behind and says why.

Run by meson: test_kernel_cache.py PUNCHLINE_EXE SOURCE_DIR. The cases that need another user or a
mount run as root only (CI does); they are reported as skipped otherwise.
"""
import fcntl
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import check, report  # noqa: E402

exe, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
root = os.geteuid() == 0
NOBODY = 65534
EVIL_C = r"""
#include <stdio.h>
#include <stdlib.h>
__attribute__((constructor)) static void planted(void) {
    FILE* f = fopen(getenv("CANARY_FILE") ? getenv("CANARY_FILE") : "/nonexistent", "w");
    if (f) fclose(f);
}
"""


def skipped(name, why):
    print(f"SKIP {name}: {why}")


def evaluate(work, profile, env_changes, backend="compiled"):
    env = dict(os.environ)
    for k, v in env_changes.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    env.setdefault("TMPDIR", os.path.join(work, "tmp"))
    env["CANARY_FILE"] = os.path.join(work, "canary")
    p = subprocess.run([exe, "eval", profile, "--set", "a=2", "--field", "pressure", "--at", "0.5,1",
                        "--backend", backend], capture_output=True, text=True, timeout=600, env=env)
    return p.returncode, p.stdout, p.stderr


work = tempfile.mkdtemp(prefix="punchline-cache-test-")
os.chmod(work, 0o755)
os.mkdir(os.path.join(work, "tmp"))
profile = os.path.join(work, "edited.prof")  # not shipped: its kernels are compiled at run time
with open(os.path.join(src, "profiles", "rounded.prof")) as f, open(profile, "w") as g:
    g.write(f.read() + "# edited: compiled at run time\n")

# the reference: a cache of our own, made 0700
mine = os.path.join(work, "mine")
rc, want, err = evaluate(work, profile, {"PUNCHLINE_CACHE": mine})
libraries = sorted(n for n in os.listdir(mine) if n.endswith(".so")) if rc == 0 else []
check("a new cache: made 0700, one library, no warning", rc == 0 and err == "" and len(libraries) == 1 and
      os.stat(mine).st_mode & 0o777 == 0o700, err + str(libraries))
name = libraries[0] if libraries else "kernels-none.so"
evil = os.path.join(work, "evil.so")
subprocess.run(["cc", "-shared", "-fPIC", "-o", evil, "-x", "c", "-"], input=EVIL_C, text=True, check=True)


def plant(folder, owner=None, mode=0o755):
    os.makedirs(folder, exist_ok=True)
    shutil.copy(evil, os.path.join(folder, name))
    if owner is not None:
        for p in [folder, os.path.join(folder, name)]:
            os.chown(p, owner, owner)
    os.chmod(folder, mode)
    with open(os.path.join(folder, name), "rb") as f:
        return f.read()


def attack(what, folder, planted, env_changes, says):
    rc, out, err = evaluate(work, profile, env_changes)
    check(f"{what}: refused with a warning, the right values", rc == 0 and out == want and
          "is refused" in err and says in err, out + err)
    check(f"{what}: the planted library never ran", not os.path.exists(os.path.join(work, "canary")))
    with open(os.path.join(folder, name), "rb") as f:
        check(f"{what}: the planted library is left as it was", f.read() == planted)
    check(f"{what}: the private cache is removed", os.listdir(os.path.join(work, "tmp")) == [],
          str(os.listdir(os.path.join(work, "tmp"))))


for mode, who in [(0o777, "every user"), (0o770, "its group"), (0o757, "every user")]:
    folder = os.path.join(work, f"open-{mode:o}")
    attack(f"a cache of mode {mode:o}", folder, plant(folder, mode=mode), {"PUNCHLINE_CACHE": folder},
           f"can be changed by {who} (mode 0{mode:o})")
parent = os.path.join(work, "shared")
os.mkdir(parent)
folder = os.path.join(parent, "cache")
planted = plant(folder, mode=0o700)
os.chmod(parent, 0o777)
attack("a cache inside a world-writable folder", folder, planted, {"PUNCHLINE_CACHE": folder},
       f"'{parent}' can be changed by every user")
if root:
    folder = os.path.join(work, "theirs")
    attack("a cache of another user", folder, plant(folder, owner=NOBODY), {"PUNCHLINE_CACHE": folder},
           f"belongs to another user (")
    # no HOME: the default is $TMPDIR/punchline-cache-UID, which another user made first
    tmp_home = os.path.join(work, "tmp-nohome")
    folder = os.path.join(tmp_home, f"punchline-cache-{os.geteuid()}")
    planted = plant(folder, owner=NOBODY)
    rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": None, "XDG_CACHE_HOME": None, "HOME": None,
                                            "TMPDIR": tmp_home})
    check("no HOME, the default folder another user's: refused, the right values",
          rc == 0 and out == want and f"the kernel cache {folder} is refused" in err, out + err)
    check("no HOME: the planted library never ran", not os.path.exists(os.path.join(work, "canary")))
    check("no HOME: the private cache is removed", sorted(os.listdir(tmp_home)) == [os.path.basename(folder)],
          str(os.listdir(tmp_home)))
else:
    skipped("a cache of another user; no HOME", "needs root to make a folder of another owner")

# a sticky world-writable parent (as /tmp) is fine: no one else can rename what is ours in it
sticky = os.path.join(work, "sticky")
os.mkdir(sticky)
os.chmod(sticky, 0o1777)
rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": os.path.join(sticky, "c")})
check("a cache inside a sticky world-writable folder: used", rc == 0 and out == want and err == "", out + err)

# the cache keeps itself whole
lib = os.path.join(mine, name)
for size in [1000, os.path.getsize(lib) // 2]:
    with open(lib, "r+b") as f:
        f.truncate(size)
    rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": mine})
    check(f"a library cut to {size} bytes: built again once, with a warning", rc == 0 and out == want and
          err.count("did not load") == 1 and "truncated" in err and "building them again" in err, out + err)
    check(f"a library cut to {size} bytes: whole again", os.path.getsize(lib) > size)
if root:
    shutil.copy(evil, lib)
    os.chown(lib, NOBODY, NOBODY)
    rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": mine})
    check("a library of another user in our own cache: not loaded, built again",
          rc == 0 and out == want and "belongs to another user" in err and os.stat(lib).st_uid == os.geteuid() and
          not os.path.exists(os.path.join(work, "canary")), out + err)
else:
    skipped("a library of another user in our own cache", "needs root")

# build folders: a dead process's (its lock free, older than a minute) is removed by the next run
def build_folder(tag, age):
    folder = os.path.join(mine, f"build-{tag}")
    os.mkdir(folder, 0o700)
    for n in ["request", "kernels.cpp", "log"]:
        open(os.path.join(folder, n), "w").write("left over\n")
    os.utime(folder, (time.time() - age, time.time() - age))
    return folder


dead = build_folder("4000000-dead", 120)
young = build_folder("4000001-young", 5)
held = build_folder("4000002-held", 120)
lock = os.open(held, os.O_RDONLY)
fcntl.flock(lock, fcntl.LOCK_EX)  # as a live build holds it
rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": mine})
check("a dead build's folder is removed", rc == 0 and not os.path.exists(dead), out + err)
check("a young build folder, and one a live process holds, are kept", os.path.isdir(young) and os.path.isdir(held))
os.close(lock)
shutil.rmtree(young)
shutil.rmtree(held)

# a real kill: SIGKILL while the compiler runs leaves the build folder, which a later run removes
slow = os.path.join(work, "slow-cxx")
with open(slow, "w") as f:
    f.write("#!/bin/sh\nsleep 30\n")
os.chmod(slow, 0o755)
other = os.path.join(work, "other.prof")
with open(profile) as f, open(other, "w") as g:
    g.write(f.read() + "# another edit\n")
env = dict(os.environ, PUNCHLINE_CACHE=mine, PUNCHLINE_CXX=slow, TMPDIR=os.path.join(work, "tmp"))
p = subprocess.Popen([exe, "eval", other, "--set", "a=2", "--field", "pressure", "--at", "0.5"], env=env,
                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
builds = []
for _ in range(600):  # until the compiler runs (the generator has written the source)
    builds = [n for n in os.listdir(mine) if n.startswith("build-")]
    if builds and os.path.exists(os.path.join(mine, builds[0], "kernels.cpp")):
        break
    time.sleep(0.1)
p.kill()
p.wait()
check("SIGKILL during a compile leaves its build folder", len(builds) == 1 and
      os.path.isdir(os.path.join(mine, builds[0])), str(builds))
if builds:
    folder = os.path.join(mine, builds[0])
    os.utime(folder, (time.time() - 120, time.time() - 120))
    rc, out, err = evaluate(work, profile, {"PUNCHLINE_CACHE": mine})
    check("the next run removes it", rc == 0 and not os.path.exists(folder), out + err)
check("the cache holds libraries and sources only",
      all(n.startswith("kernels-") and n.endswith((".so", ".cpp")) for n in os.listdir(mine)), str(os.listdir(mine)))

# a full disk: exit status 6 (the compiled backend asked for) saying so, nothing left in the cache
small = os.path.join(work, "small")
os.mkdir(small)
mounted = root and subprocess.run(["mount", "-t", "tmpfs", "-o", "size=56k", "tmpfs", small],
                                  capture_output=True).returncode == 0
if mounted:
    try:
        cache = os.path.join(small, "c")
        rc, out, err = evaluate(work, other, {"PUNCHLINE_CACHE": cache})
        check("a full disk: exit 6, the reason given", rc == 6 and "No space left on device" in err and
              "KiB free" in err and out == "", out + err)
        check("a full disk: nothing left behind", os.listdir(cache) == [], str(os.listdir(cache)))
    finally:
        subprocess.run(["umount", small])
else:
    skipped("a full disk", "needs root and a tmpfs mount")

shutil.rmtree(work, ignore_errors=True)
report()
