"""The OpenFOAM case folder of a :class:`~verification.openfoam.setup.FlowSetup`, as text.

:func:`write_case` writes ``system/`` (blockMeshDict, controlDict, fvSchemes, fvSolution,
decomposeParDict), ``constant/`` (g, transportProperties, turbulenceProperties and, for a
periodic layer or channel, fvOptions) and ``0/`` (U, p_rgh and alpha.water with the exact initial
fractions). The numerics follow the interFoam/laminar/damBreak tutorial (MULES, vanLeer on
alpha, PIMPLE with 3 pressure correctors) with two changes for a viscoplastic mud: the
momentum predictor is on, so the large capped viscosity is implicit, and U is solved with
PBiCGStab (a diffusion-dominated system).

The mud is the phase ``water`` (so its fraction is ``alpha.water``) with interFoam's
``HerschelBulkley`` viscosity, nu = min(nu0, (tau0 + k gamma_dot^n) / gamma_dot), kinematic
tau0 = tau_c / rho and k = K / rho, or (a water-like case, ``setup.law``) ``Newtonian`` with
nu = nu0; the air is Newtonian. No surface tension. The walls (bed, upstream) are ``noSlip``
or, for a frictionless case, ``slip`` (``setup.walls``).

A periodic layer cannot carry the along-slope gravity in ``g``: interFoam's p_rgh = p - rho
g.x would then grow along x and not be periodic. There g = (0, -g cos(theta), 0) and the
drive rho g sin(theta) is a momentum source (vectorSemiImplicitSource) in each phase's cell
zone (the mesh's lower block is the mud, the upper the air: a flat interface that stays flat).

A ``channel`` (plane Poiseuille) is the liquid alone (alpha = 1 everywhere) between two no-slip
walls with cyclic ends: g = 0, the drive rho body_force a momentum source over all cells, and,
the domain being closed, p_rgh referenced to 0 in cell 0 (PIMPLE's pRefCell / pRefValue).
"""
from pathlib import Path

import numpy as np

from .setup import AIR_VISCOSITY, FlowSetup

__all__ = ["write_case", "case_files", "sampling_step"]

_HEADER = """\
FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    location    "{location}";
    object      {name};
}}
"""


def _file(cls, location, name, body) -> str:
    return _HEADER.format(cls=cls, location=location, name=name) + "\n" + body.strip() + "\n"


def _num(value) -> str:
    return repr(float(value))


def sampling_step(times) -> float:
    """The largest interval [s] (a whole number of microseconds) of which every time is a multiple."""
    from math import gcd

    ticks = [int(round(t * 1e6)) for t in times if t > 0.0]
    step = 0
    for tick in ticks:
        step = gcd(step, tick)
    if step == 0:
        raise ValueError(f"no positive sample time in {times}")
    return step * 1e-6


def _mud_rows(setup: FlowSetup) -> int:
    """Periodic layer: the number of full mud rows at the bottom (the lower block)."""
    full = np.all(setup.alpha0 >= 1.0 - 1e-12, axis=1)
    rows = int(np.argmin(full)) if not full.all() else setup.ny
    if not (np.all(setup.alpha0[:rows] >= 1.0 - 1e-12) and np.all(setup.alpha0[rows:] <= 1e-12)):
        raise ValueError("a periodic layer must fill whole rows of cells from the bed up")
    return rows


_CHANNEL_PATCHES = """\
    bed { type wall; faces ((0 1 5 4)); }
    top { type wall; faces ((3 7 6 2)); }
    left { type cyclic; neighbourPatch right; faces ((0 4 7 3)); }
    right { type cyclic; neighbourPatch left; faces ((1 2 6 5)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }"""
"""The plane channel's single block: no-slip bed and top, periodic ends."""

_FLUME_PATCHES = """\
    bed { type wall; faces ((0 1 5 4)); }
    upstream { type wall; faces ((0 4 7 3)); }
    atmosphere { type patch; faces ((3 7 6 2) (1 2 6 5)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }"""
"""The flume's single block: no-slip bed and upstream wall, open top and downstream end."""


def block_mesh_dict(setup: FlowSetup) -> str:
    x0, x1, y1, dz = setup.x0, setup.x1, setup.y1, setup.cell
    if setup.boundaries == "periodic":
        ny_mud = _mud_rows(setup)
        ym = ny_mud * setup.cell
        vertices = [(x0, 0, 0), (x1, 0, 0), (x1, ym, 0), (x0, ym, 0),
                    (x0, 0, dz), (x1, 0, dz), (x1, ym, dz), (x0, ym, dz),
                    (x1, y1, 0), (x0, y1, 0), (x1, y1, dz), (x0, y1, dz)]
        blocks = (f"    hex (0 1 2 3 4 5 6 7) mud ({setup.nx} {ny_mud} 1) simpleGrading (1 1 1)\n"
                  f"    hex (3 2 8 9 7 6 10 11) air ({setup.nx} {setup.ny - ny_mud} 1) simpleGrading (1 1 1)")
        boundary = """\
    bed { type wall; faces ((0 1 5 4)); }
    left { type cyclic; neighbourPatch right; faces ((0 4 7 3) (3 7 11 9)); }
    right { type cyclic; neighbourPatch left; faces ((1 2 6 5) (2 8 10 6)); }
    atmosphere { type patch; faces ((9 11 10 8)); }
    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7) (3 9 8 2) (7 6 10 11)); }"""
    else:
        vertices = [(x0, 0, 0), (x1, 0, 0), (x1, y1, 0), (x0, y1, 0),
                    (x0, 0, dz), (x1, 0, dz), (x1, y1, dz), (x0, y1, dz)]
        blocks = f"    hex (0 1 2 3 4 5 6 7) ({setup.nx} {setup.ny} 1) simpleGrading (1 1 1)"
        boundary = _CHANNEL_PATCHES if setup.boundaries == "channel" else _FLUME_PATCHES
    points = "\n".join(f"    ({_num(x)} {_num(y)} {_num(z)})" for x, y, z in vertices)
    body = f"""\
scale 1;

vertices
(
{points}
);

blocks
(
{blocks}
);

boundary
(
{boundary}
);
"""
    return _file("dictionary", "system", "blockMeshDict", body)


def sample_interval(setup: FlowSetup) -> float:
    """The interval [s] of the sampled writes: ``setup.sample_step``, else :func:`sampling_step`
    of the sample times below t_end (t_end itself is written at the end of the run)."""
    if setup.sample_step is not None:
        return setup.sample_step
    times = [t for t in setup.sample_times if t < setup.t_end * (1 - 1e-12)] or [setup.t_end]
    return sampling_step(times)


def _velocity_writes(setup: FlowSetup) -> str:
    """A second writeObjects for U at the velocity times (until the last of them)."""
    if not setup.velocity_times or "U" in setup.fields:
        return ""
    times = sorted(setup.velocity_times)
    return f"""
    velocities
    {{
        type            writeObjects;
        libs            (utilityFunctionObjects);
        objects         (U);
        writeOption     anyWrite;
        writeControl    adjustableRunTime;
        writeInterval   {_num(sampling_step(times) if len(times) > 1 else times[0])};
        timeEnd         {_num(times[-1] * (1 + 1e-9))};
    }}
"""


def control_dict(setup: FlowSetup) -> str:
    step = sample_interval(setup)
    if setup.velocity_times and "U" not in setup.fields:
        velocity_step = sampling_step(sorted(setup.velocity_times)) if len(setup.velocity_times) > 1 else step
        step_limit = min(step, velocity_step)
    else:
        step_limit = step
    fields = " ".join(setup.fields)
    body = f"""\
application     interFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         {_num(setup.t_end)};
deltaT          {_num(min(1e-4, setup.max_delta_t))};
writeControl    adjustableRunTime;
writeInterval   {_num(setup.t_end)};
purgeWrite      0;
writeFormat     ascii;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   10;
runTimeModifiable no;
adjustTimeStep  yes;
maxCo           {_num(setup.max_courant)};
maxAlphaCo      {_num(setup.max_courant)};
maxDeltaT       {_num(min(setup.max_delta_t, step_limit))};

functions
{{
    samples
    {{
        type            writeObjects;
        libs            (utilityFunctionObjects);
        objects         ({fields});
        writeOption     anyWrite;
        writeControl    adjustableRunTime;
        writeInterval   {_num(step)};
    }}
{_velocity_writes(setup)}}}
"""
    return _file("dictionary", "system", "controlDict", body)


def fv_schemes() -> str:
    body = """\
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U)   Gauss linearUpwind grad(U);
    div(phi,alpha)  Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""
    return _file("dictionary", "system", "fvSchemes", body)


def fv_solution(closed: bool = False) -> str:
    """``closed`` (a channel: no pressure boundary): p_rgh is referenced to 0 in cell 0."""
    reference = "\n    pRefCell            0;\n    pRefValue           0;" if closed else ""
    body = f"""\
solvers
{{
    "alpha.water.*"
    {{
        nAlphaCorr      2;
        nAlphaSubCycles 1;
        cAlpha          1;
        MULESCorr       yes;
        nLimiterIter    5;
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-8;
        relTol          0;
    }}
    "pcorr.*" {{ solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }}
    p_rgh {{ solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }}
    p_rghFinal {{ $p_rgh; relTol 0; }}
    "U.*" {{ solver PBiCGStab; preconditioner DILU; tolerance 1e-8; relTol 0; }}
}}

PIMPLE
{{
    momentumPredictor   yes;
    nOuterCorrectors    1;
    nCorrectors         3;
    nNonOrthogonalCorrectors 0;{reference}
}}

relaxationFactors {{ equations {{ ".*" 1; }} }}
"""
    return _file("dictionary", "system", "fvSolution", body)


def decompose_par_dict(setup: FlowSetup, processes: int) -> str:
    split = f"({processes} 1 1)" if setup.boundaries == "flume" else f"(1 {processes} 1)"
    body = f"""\
numberOfSubdomains {processes};
method          simple;
coeffs
{{
    n           {split};
}}
"""
    return _file("dictionary", "system", "decomposeParDict", body)


def gravity_field(setup: FlowSetup) -> str:
    gx, gy, gz = setup.gravity
    if setup.boundaries == "periodic":
        gx = 0.0          # the along-slope drive is a momentum source (module doc)
    elif setup.boundaries == "channel":
        gx = gy = gz = 0.0   # the drive is a momentum source; no weight across the closed channel
    body = f"dimensions      [0 1 -2 0 0 0 0];\nvalue           ({_num(gx)} {_num(gy)} {_num(gz)});\n"
    return _file("uniformDimensionedVectorField", "constant", "g", body)


def transport_properties(setup: FlowSetup) -> str:
    if setup.law == "Newtonian":
        liquid = f"""\
    transportModel  Newtonian;
    nu      [0 2 -1 0 0 0 0] {_num(setup.nu0)};"""
    else:
        liquid = f"""\
    transportModel  HerschelBulkley;
    HerschelBulkleyCoeffs
    {{
        k       [0 2 -1 0 0 0 0] {_num(setup.k)};
        n       [0 0 0 0 0 0 0] {_num(setup.n)};
        tau0    [0 2 -2 0 0 0 0] {_num(setup.tau0)};
        nu0     [0 2 -1 0 0 0 0] {_num(setup.nu0)};
    }}"""
    body = f"""\
phases (water air);

water
{{
{liquid}
    rho     [1 -3 0 0 0 0 0] {_num(setup.rho)};
}}

air
{{
    transportModel  Newtonian;
    nu      [0 2 -1 0 0 0 0] {_num(AIR_VISCOSITY)};
    rho     [1 -3 0 0 0 0 0] {_num(setup.rho_air)};
}}

sigma   [1 0 -2 0 0 0 0] 0;
"""
    return _file("dictionary", "constant", "transportProperties", body)


def fv_options(setup: FlowSetup) -> str:
    """Periodic layer: rho g sin(theta) [N/m^3] along x in the mud zone, rho_air g sin(theta) in the air;
    channel: rho body_force over all cells."""
    if setup.boundaries == "channel":
        drives = (("channel", setup.rho, setup.body_force, "selectionMode   all;"),)
    else:
        drives = tuple((zone, rho, setup.gravity[0], f"selectionMode   cellZone;\n    cellZone        {zone};")
                       for zone, rho in (("mud", setup.rho), ("air", setup.rho_air)))
    sources = []
    for zone, rho, gx, selection in drives:
        sources.append(f"""\
{zone}Drive
{{
    type            vectorSemiImplicitSource;
    active          yes;
    {selection}
    volumeMode      specific;
    injectionRateSuSp
    {{
        U           (({_num(rho * gx)} 0 0) 0);
    }}
}}
""")
    return _file("dictionary", "constant", "fvOptions", "\n".join(sources))


def _patches(setup: FlowSetup, kind: str) -> str:
    """The boundaryField of field ``kind`` (U, p_rgh or alpha)."""
    walls = {"periodic": ("bed",), "channel": ("bed", "top")}.get(setup.boundaries, ("bed", "upstream"))
    wall = {"U": f"type {setup.walls};", "p_rgh": "type fixedFluxPressure; value uniform 0;",
            "alpha": "type zeroGradient;"}[kind]
    atmosphere = {"U": "type pressureInletOutletVelocity; value uniform (0 0 0);",
                  "p_rgh": "type totalPressure; p0 uniform 0; value uniform 0;",
                  "alpha": "type inletOutlet; inletValue uniform 0; value uniform 0;"}[kind]
    lines = [f"    {name} {{ {wall} }}" for name in walls]
    if setup.boundaries != "channel":
        lines.append(f"    atmosphere {{ {atmosphere} }}")
    if setup.boundaries in ("periodic", "channel"):
        lines += ["    left { type cyclic; }", "    right { type cyclic; }"]
    lines.append("    frontAndBack { type empty; }")
    return "boundaryField\n{\n" + "\n".join(lines) + "\n}\n"


def alpha_field(setup: FlowSetup) -> str:
    values = np.clip(np.asarray(setup.alpha0, float).ravel(), 0.0, 1.0)   # cell i + nx j
    listing = "\n".join(repr(float(v)) if 0.0 < v < 1.0 else str(int(v)) for v in values)
    body = (f"dimensions      [0 0 0 0 0 0 0];\n\n"
            f"internalField   nonuniform List<scalar>\n{values.size}\n(\n{listing}\n)\n;\n\n"
            + _patches(setup, "alpha"))
    return _file("volScalarField", "0", "alpha.water", body)


def velocity_field(setup: FlowSetup) -> str:
    body = "dimensions      [0 1 -1 0 0 0 0];\n\ninternalField   uniform (0 0 0);\n\n" + _patches(setup, "U")
    return _file("volVectorField", "0", "U", body)


def pressure_field(setup: FlowSetup) -> str:
    body = "dimensions      [1 -1 -2 0 0 0 0];\n\ninternalField   uniform 0;\n\n" + _patches(setup, "p_rgh")
    return _file("volScalarField", "0", "p_rgh", body)


def case_files(setup: FlowSetup, processes: int = 1) -> dict:
    """{relative path: text} of the whole case folder."""
    files = {
        "system/blockMeshDict": block_mesh_dict(setup),
        "system/controlDict": control_dict(setup),
        "system/fvSchemes": fv_schemes(),
        "system/fvSolution": fv_solution(closed=setup.boundaries == "channel"),
        "system/decomposeParDict": decompose_par_dict(setup, processes),
        "constant/g": gravity_field(setup),
        "constant/transportProperties": transport_properties(setup),
        "constant/turbulenceProperties": _file("dictionary", "constant", "turbulenceProperties",
                                               "simulationType  laminar;"),
        "0/U": velocity_field(setup),
        "0/p_rgh": pressure_field(setup),
        "0/alpha.water": alpha_field(setup),
    }
    if setup.boundaries in ("periodic", "channel"):
        files["constant/fvOptions"] = fv_options(setup)
    return files


def write_case(folder, setup: FlowSetup, processes: int = 1) -> Path:
    """Write the case folder (created if needed) and return it."""
    folder = Path(folder)
    for relative, text in case_files(setup, processes).items():
        path = folder / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return folder
