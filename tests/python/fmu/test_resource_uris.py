"""fmi2Instantiate's resourceLocation (FMI 2.0 section 2.1.5: a URI of the
resources folder, "file:///" and "file:/" forms named, any file URI
allowed) through the physics FMU, the FMU whose instances read their
resources folder (controller_fmu/fmi/fmi2_functions.c: resource_path).
The forms of RFC 8089 a host may pass (file:///path, file://localhost/path,
file:/path), percent-encoded bytes decoded, and the ones that are no local
path refused with a NULL instance."""
from __future__ import annotations

import shutil
from ctypes import byref
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CoSimulation

from helpers import ROOT

# The scratch tree's own build when the mutation campaign runs this file.
PHYSICS_FMU = ROOT / "build" / "physics-fmus" / "atron-crawler.fmu"


@pytest.fixture(scope="module")
def unpacked(tmp_path_factory):
    if not PHYSICS_FMU.is_file():
        pytest.fail(f"{PHYSICS_FMU} is missing: run `make physics-fmu` (make test does it)")
    # A space and a percent sign in the path: Path.as_uri escapes them.
    where = tmp_path_factory.mktemp("uris") / "unpacked 100%"
    extract(str(PHYSICS_FMU), unzipdir=str(where))
    return where, read_model_description(str(PHYSICS_FMU))


def instantiate(where: Path, md, uri: str):
    """(the slave, its instance or None) for resourceLocation `uri`."""
    s = FMU2Slave(guid=md.guid, unzipDirectory=str(where), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName="uri")
    s.callbacks = defaultCallbacks
    c = s.fmi2Instantiate(b"uri", fmi2CoSimulation, md.guid.encode(), uri.encode(), byref(s.callbacks),
                          False, False)
    s.component = c
    return s, c


def steps_the_robot(s, md) -> None:
    """The instance is the robot its resources folder holds: it initializes
    and steps, its centre of mass above the floor (top at y = -0.5 m, y up:
    ussr-models.md's conventions)."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.05)
    assert s.getReal([vr["com[2]"]])[0] > -0.5
    s.terminate()
    s.fmi2FreeInstance(s.component)
    s.freeLibrary()


def forms(resources: Path) -> dict[str, str]:
    path = resources.as_uri()[len("file://"):]     # percent-encoded, from the root
    return {"file:///": "file://" + path,              # what fmpy passes
            "file://localhost/": "file://localhost" + path,
            "file:/": "file:" + path}


@pytest.mark.parametrize("form", ["file:///", "file://localhost/", "file:/"])
def test_each_local_file_uri_form_finds_the_resources(unpacked, form):
    where, md = unpacked
    uri = forms(where / "resources")[form]
    assert "%20" in uri and "%25" in uri  # the percent-encoded bytes are decoded
    s, c = instantiate(where, md, uri)
    assert c is not None, f"fmi2Instantiate refused {uri}"
    steps_the_robot(s, md)


def test_an_escape_is_decoded_not_taken_literally(unpacked, tmp_path):
    """A folder whose name is the escape itself ("a%20b") is not the one
    "a%20b" names in a URI ("a b")."""
    where, md = unpacked
    literal = tmp_path / "a%20b"
    shutil.copytree(where / "resources", literal)
    s, c = instantiate(where, md, "file://" + str(literal))   # names tmp/a b: no such folder
    assert c is None
    s.freeLibrary()


@pytest.mark.parametrize("uri", [
    "file://otherhost{path}",       # another machine's file
    "http://localhost{path}",       # not a file URI
    "{path}",                       # a path, not a URI
    "file:relative/resources",      # no absolute path
    "file:///no/such/folder/resources",
    "file://{path}%00",             # an escaped NUL
    "file://{path}%2",              # a truncated escape
])
def test_a_uri_that_names_no_local_resources_folder_is_refused(unpacked, uri):
    where, md = unpacked
    path = (where / "resources").as_uri()[len("file://"):]
    s, c = instantiate(where, md, uri.format(path=path))
    assert c is None, uri
    s.freeLibrary()
