"""Issue 19: every option of every wrsim command is accepted by the matching Python call, or
is listed here as CLI-only with the reason. The options are read from `wrsim CMD --help`, so
a new CLI option fails this test until Python takes it (or it is listed below). An option is
accepted when the function has a parameter of its name (``--freq`` -> ``freq`` or
``freq_Hz``: a unit suffix is allowed) or takes ``**settings`` and the library's binding
knows the setting (wr_api_setting_known: the same name = value layer the functions use).
The table in python/README.md lists each command beside its call; checked here too."""
import inspect
import os
import re
import subprocess

import pytest

import wrsim

CLI = os.environ.get("WRSIM_CLI", "wrsim")
README = os.path.join(os.path.dirname(__file__), "..", "README.md")

CALLS = {
    "params": wrsim.params, "harmonic": wrsim.harmonic, "sweep": wrsim.sweep,
    "contact": wrsim.contact, "receptance": wrsim.receptance, "fit": wrsim.fit,
    "roughness": wrsim.roughness, "random": wrsim.random, "study": wrsim.study,
    "flat": wrsim.flat, "emission": wrsim.emission, "impact": wrsim.impact,
    "threshold": wrsim.threshold, "decay": getattr(wrsim, "decay", None),
}
# commands that are not one computation: what Python does instead
CLI_COMMANDS = {
    "batch": "a table of cases: wrsim.run_many(cases, processes=N) runs them through the "
             "library (same numbers); results.csv, resume and MPI ranks are the CLI's",
    "reproduce": "the paper's whole reproduction job writing its figures and claims report; "
                 "each of its studies is a function here",
}
# options that shape the CLI's output, not the computation (every command)
OUTPUT = {
    "json": "the result is a dict (Result.to_dict() is the --json)",
    "out": "results are numpy arrays; Result.to_frame() / numpy.savetxt write files",
    "plot": "wrsim.plot draws the figures (matplotlib)",
    "case": "an INI case file of options: Python takes keyword arguments (a dict: **case)",
    "help": "help(wrsim.<function>)",
}
CLI_ONLY = {
    "flat": {"speeds": "one speed per call: a list is a loop (or run_many)"},
    "receptance": {
        "fmin": "the frequencies are f_Hz, any numpy array", "fmax": "as fmin",
        "points": "as fmin", "grid": "as fmin", "thirds": "as fmin", "freqs": "as fmin",
        "peaks": "the peaks of the printed curve: scipy.signal.find_peaks on |alpha|"},
}


def cli_options(cmd):
    text = subprocess.run([CLI, cmd, "--help"], check=True, capture_output=True,
                          text=True).stdout
    return sorted(set(re.findall(r"^  --([a-zA-Z0-9-]+)", text, re.M)))


def commands():
    text = subprocess.run([CLI, "--help"], check=True, capture_output=True, text=True).stdout
    return re.findall(r"^  ([a-z][a-z-]+)  ", text, re.M)


PYTHON_NAMES = {"from": "from_value"}  # `from` is a Python keyword


def accepts(fn, opt):
    params = inspect.signature(fn).parameters
    name = PYTHON_NAMES.get(opt, opt.replace("-", "_"))
    if any(p == name or wrsim._UNIT.sub("", p) == name for p in params):
        return True  # its own parameter, with or without its unit
    takes_settings = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    return takes_settings and bool(wrsim._lib.wr_api_setting_known(opt.encode()))


def test_every_command_has_a_python_call_or_a_reason():
    for cmd in commands():
        assert cmd in CLI_COMMANDS or CALLS.get(cmd) is not None, \
            "wrsim %s has no Python function and no reason in CLI_COMMANDS" % cmd


@pytest.mark.parametrize("cmd", sorted(CALLS))
def test_every_option_is_accepted_or_cli_only(cmd):
    fn = CALLS[cmd]
    assert fn is not None, "wrsim.%s is missing" % cmd
    missing = [o for o in cli_options(cmd)
               if o not in OUTPUT and o not in CLI_ONLY.get(cmd, {}) and not accepts(fn, o)]
    assert not missing, "wrsim %s: options not accepted by wrsim.%s: %s" % (
        cmd, fn.__name__, ", ".join("--" + o for o in missing))


def test_the_cli_only_lists_name_real_options():
    for cmd, opts in CLI_ONLY.items():
        have = cli_options(cmd)
        for o in opts:
            assert o in have, "CLI_ONLY[%r] lists --%s, which wrsim %s does not have" % (
                cmd, o, cmd)


def test_the_readme_table_lists_every_command():
    with open(README) as f:
        text = f.read()
    for cmd in commands():
        assert re.search(r"^\| `%s` \|" % re.escape(cmd), text, re.M), \
            "python/README.md: no table row for `%s`" % cmd


def test_the_packages_option_lists_are_the_clis():
    """python/wrsim/_options.py (python/tools/cli_options.py) is what the CLI has now."""
    from wrsim._options import OPTIONS
    assert sorted(OPTIONS) == sorted(commands())
    for cmd in commands():
        assert sorted(OPTIONS[cmd]) == cli_options(cmd), \
            "regenerate python/wrsim/_options.py (python/tools/cli_options.py): %s" % cmd


@pytest.mark.parametrize("fn, kw, opt", [
    (wrsim.sweep, dict(length=0.3), "length"),
    (wrsim.harmonic, dict(roughness_file="r.csv"), "roughness-file"),
    (wrsim.flat, dict(seed=5), "seed"),
    (wrsim.decay, dict(load="50kN"), "load"),
    (wrsim.params, dict(moving=True), "moving"),
    (wrsim.impact, dict(period=0.1), "period"),
    (wrsim.study, dict(contact_filter="hertz"), "contact-filter"),
])
def test_an_option_of_another_command_is_refused_as_the_cli_refuses_it(fn, kw, opt):
    with pytest.raises(wrsim.WrsimValueError, match="has no option --%s" % opt):
        fn(**kw)
    cmd = fn.__name__
    r = subprocess.run([CLI, cmd, "--" + opt, str(next(iter(kw.values())))],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "unknown option '--%s'" % opt in r.stderr, r.stderr
