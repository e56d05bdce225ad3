"""The FMU adapter's boundary (issue 42): the binary and its Python side share one definition of
the integers they pass (planing_fmi2.ABI, written as the binary's planing_abi.h), the binary is
declared by the FMI 2.0 standard's own headers, and nothing in
the project calls pythonfmu's private members (the slave base has public state and log methods)."""
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NATIVE = ROOT / "fmu_src" / "planing" / "fmi" / "native"


def test_the_binary_is_compiled_from_the_adapters_abi():
    import runpy
    from planing.fmi.build import abi_header
    abi = runpy.run_path(str(NATIVE / "planing_fmi2.py"))["ABI"]
    header = dict(re.findall(r"#define PLANING_ABI_(\w+) (\d+)", abi_header()))
    assert {k: int(v) for k, v in header.items()} == abi
    # the adapter's own constants are built from it
    ns = runpy.run_path(str(NATIVE / "planing_fmi2.py"))
    assert ns["HAS_LOGS"] == abi["HAS_LOGS"] and ns["INTERRUPTED"] == 1 << abi["INTERRUPTED_BIT"]
    # and the C side writes none of these numbers as a bare literal
    c = (NATIVE / "fmi2_python.c").read_text()
    for bare in (r"&\s*8\b", r"~8L", r">>\s*4\b", r"<<\s*40\b", r">>\s*40\b", r">=\s*16\b"):
        assert not re.search(bare, c), bare
    assert '#include "planing_abi.h"' in c


def test_the_binary_is_declared_by_the_standards_headers():
    """The FMI 2.0 types and prototypes come from the vendored headers of the standard, not from
    declarations of the project's own (a signature that differs from the standard's does not
    compile)."""
    c = (NATIVE / "fmi2_python.c").read_text()
    assert '#include "fmi2Functions.h"' in c
    assert not re.search(r"typedef\s+[^;]*\bfmi2(Status|Component|CallbackFunctions|ValueReference)\s*;", c)
    host = (ROOT / "tests" / "hosts" / "fmi2_host.h").read_text()      # (and the test hosts are too)
    assert '#include "fmi2FunctionTypes.h"' in host and "typedef struct" not in host
    for h in ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"):
        assert "BSD License" in (NATIVE / "fmi2" / h).read_text(), h


def test_no_private_member_of_pythonfmu_is_used():
    private = re.compile(r"\b(_get_fmu_state|_set_fmu_state|_fmu_state_to_bytes|_fmu_state_from_bytes|"
                         r"_get_log_queue)\b")
    used = [f"{p.relative_to(ROOT)}:{i}" for p in (ROOT / "fmu_src").rglob("*.py")
            for i, line in enumerate(p.read_text().splitlines(), 1) if private.search(line)]
    assert not used, used
    adapter = (NATIVE / "planing_fmi2.py").read_text()
    assert "log_queue" not in adapter and "take_log()" in adapter and "has_log()" in adapter


def test_the_slave_base_hands_its_log_over_once():
    from pythonfmu.enums import Fmi2Status
    from planing.fmi.base import PlaningSlave

    class Probe(PlaningSlave):
        def do_step(self, current_time, step_size):
            return True
    s = Probe(instance_name="probe")
    s.log("first", Fmi2Status.warning)
    s.log("second", Fmi2Status.error)
    assert s.has_log()
    taken = s.take_log()
    assert [(st, text) for st, _, text in taken] == [(1, "first"), (3, "second")]
    assert s.take_log() == [] and not s.has_log()
