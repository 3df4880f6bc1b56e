"""Compile the symbolic equations of a layout to numba functions, cached on disk.

The expressions of :func:`railvib.vehicle.equations.derive` go through SymPy's common
subexpression elimination (:func:`sympy.cse`) and its Python code printer, which is what
``lambdify(..., cse=True)`` does; the generated code writes into arrays the caller owns instead
of returning new ones (no allocation inside the time loop) and is compiled with
:func:`railvib._jit.jitted` (numba, cached on disk) like every other kernel.

The generated source is stored as text in ``<cache>/vehicle/<key>.py``, where ``<cache>`` is
``$RAILVIB_CACHE`` or else the user cache folder of railvib (platformdirs), and ``<key>`` hashes
the layout structure, the railvib version, :data:`GENERATOR_VERSION` and the source of the
generating modules. It is written to a
temporary file and moved in place with :func:`os.replace`, so two processes writing the same key
never leave a half-written file; it is loaded by importing that text (no pickle). Numba caches
the machine code next to it, so a later run does no symbolic work and no compilation.

The generated functions (all arrays float64, C-contiguous; ``n`` coordinates, ``n_wheel``
wheels, ``n_element`` force elements)::

    mass_matrix_and_force(q, qdot, wheel_force, params, laws, mass_matrix, force)
        q, qdot (n,), wheel_force (n_wheel,) [N, compression > 0]  ->  writes
        mass_matrix (n, n) and force (n,) so that  mass_matrix @ qddot = force
    wheel_contact(q, qdot, params, position, velocity, jacobian)
        writes the contact point heights position (n_wheel,) [m, z down], their rates
        velocity (n_wheel,) [m/s] and d position / d q, jacobian (n_wheel, n)
    element_state(q, qdot, params, extension, rate)
        writes the force element extensions (n_element,) [m] and rates [m/s] (diagnostics;
        compiled on its first call)
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import sys
import tempfile
from pathlib import Path

from railvib._version import __version__
from railvib.conventions import GRAVITY
from railvib.vehicle.layout import Layout

GENERATOR_VERSION = "3"
"""Bump when the generated code changes for the same layout."""


def cache_directory() -> Path:
    """The folder of the compiled vehicle layouts."""
    root = os.environ.get("RAILVIB_CACHE")
    if not root:
        import platformdirs

        root = platformdirs.user_cache_dir("railvib")
    return Path(root) / "vehicle"


def layout_key(layout: Layout) -> str:
    """Cache key of `layout`: its structure, railvib's version and the generator's (its version
    and the source of the modules that shape the generated code) [hex]."""
    text = f"{layout.structure_key()}|{__version__}|{GENERATOR_VERSION}|{GRAVITY!r}|{_generator_hash()}"
    return hashlib.sha256(text.encode()).hexdigest()[:32]


@functools.cache
def _generator_hash() -> str:
    """Hash of the modules whose code shapes the generated source, so an edited generator never
    reads a stale cache entry."""
    digest = hashlib.sha256()
    for module in ("compile.py", "equations.py", "kinematics.py", "kernels.py", "expressions.py"):
        digest.update((Path(__file__).parent / module).read_bytes())
    return digest.hexdigest()


def compiled_module(layout: Layout):
    """The module of compiled functions of `layout`, generated only when not cached."""
    key = layout_key(layout)
    name = f"railvib_vehicle_{key}"
    if name in sys.modules:
        return sys.modules[name]
    path = cache_directory() / f"{name}.py"
    if not path.is_file() or f'LAYOUT_KEY = "{key}"' not in path.read_text():
        from railvib.vehicle.equations import derive

        write_atomic(path, generate_source(derive(layout), key))
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module     # numba's cache and callers find it by name
    spec.loader.exec_module(module)
    return module


def write_atomic(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file in the same folder and os.replace."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".py")
    try:
        with os.fdopen(handle, "w") as file:
            file.write(text)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _unpack(equations, *, speeds: bool) -> list[str]:
    lines = [f"    {s} = q[{i}]" for i, s in enumerate(equations.q)]
    if speeds:
        lines += [f"    {s} = qdot[{i}]" for i, s in enumerate(equations.u)]
    lines += [f"    {s} = params[{i}]" for i, s in enumerate(equations.p)]
    return lines


def _function(header: str, equations, outputs: list, *, speeds: bool,
              extra: list[str] = ()) -> list[str]:
    """Source lines of one function: unpacking, cse temporaries, then ``target = value``."""
    import sympy
    from sympy.printing.pycode import PythonCodePrinter

    printer = PythonCodePrinter({"fully_qualified_modules": True, "standard": "python3"})
    expressions = [expression for _, expression in outputs]
    symbols = sympy.numbered_symbols("x_")
    replacements, reduced = sympy.cse(expressions, symbols=symbols, order="none")
    lines = ["@jitted", f"def {header}:"]
    lines += _unpack(equations, speeds=speeds)
    lines += [f"    {s} = {printer.doprint(e)}" for s, e in replacements]
    lines += [f"    {target} = {printer.doprint(e)}"
              for (target, _), e in zip(outputs, reduced, strict=True)]
    lines += list(extra)
    lines.append("    return None")
    return lines


def generate_source(equations, key: str) -> str:
    """Python source of the compiled functions of `equations`
    (:class:`~railvib.vehicle.equations.Equations`; see the module docstring)."""
    import sympy

    n = len(equations.q)
    n_wheel = equations.contact_position.rows
    n_element = equations.extension.rows
    M, D, W = equations.mass_matrix, equations.extension_jacobian, equations.contact_jacobian
    u = equations.u

    outputs = []
    for i in range(n):
        for j in range(i, n):
            if M[i, j] != 0:
                outputs.append((f"m_{i}_{j}", M[i, j]))
    outputs += [(f"force[{i}]", equations.bias[i]) for i in range(n)]
    extra = ["    for i in range(mass_matrix.shape[0]):",
             "        for j in range(mass_matrix.shape[1]):",
             "            mass_matrix[i, j] = 0.0"]
    for i in range(n):
        for j in range(i, n):
            if M[i, j] != 0:
                extra.append(f"    mass_matrix[{i}, {j}] = m_{i}_{j}")
                if i != j:
                    extra.append(f"    mass_matrix[{j}, {i}] = m_{i}_{j}")
    for e in range(n_element):
        nonzero = [j for j in range(n) if D[e, j] != 0]
        outputs.append((f"s_{e}", equations.extension[e]))
        outputs += [(f"d_{e}_{j}", D[e, j]) for j in nonzero]
        rate = " + ".join(f"d_{e}_{j} * {u[j]}" for j in nonzero) or "0.0"
        extra.append(f"    tension = element_tension(laws, {e}, s_{e}, {rate})")
        extra += [f"    force[{j}] -= tension * d_{e}_{j}" for j in nonzero]
    for w in range(n_wheel):
        nonzero = [j for j in range(n) if W[w, j] != 0]
        outputs += [(f"w_{w}_{j}", W[w, j]) for j in nonzero]
        extra += [f"    force[{j}] -= wheel_force[{w}] * w_{w}_{j}" for j in nonzero]

    source = [
        '"""Generated by railvib.vehicle.compile for one vehicle layout: do not edit."""',
        "import math",
        "",
        "from railvib._jit import jitted",
        "from railvib.vehicle.kernels import element_tension",
        "",
        f'LAYOUT_KEY = "{key}"',
        f"N_COORDINATE = {n}",
        f"N_WHEEL = {n_wheel}",
        f"N_ELEMENT = {n_element}",
        f"N_PARAMETER = {len(equations.p)}",
        "",
        "",
    ]
    source += _function("mass_matrix_and_force(q, qdot, wheel_force, params, laws, mass_matrix, "
                        "force)", equations, outputs, speeds=True, extra=extra)

    contact_outputs = [(f"position[{w}]", equations.contact_position[w]) for w in range(n_wheel)]
    contact_outputs += [(f"velocity[{w}]", sum((W[w, j] * u[j] for j in range(n)),
                                               sympy.Integer(0))) for w in range(n_wheel)]
    contact_outputs += [(f"jacobian[{w}, {j}]", W[w, j]) for w in range(n_wheel)
                        for j in range(n)]
    source += ["", "", *_function("wheel_contact(q, qdot, params, position, velocity, jacobian)",
                                  equations, contact_outputs, speeds=True)]

    element_outputs = [(f"extension[{e}]", equations.extension[e]) for e in range(n_element)]
    element_outputs += [(f"rate[{e}]", sum((D[e, j] * u[j] for j in range(n)),
                                           sympy.Integer(0))) for e in range(n_element)]
    source += ["", "", *_function("element_state(q, qdot, params, extension, rate)", equations,
                                  element_outputs, speeds=True)]
    return "\n".join(source) + "\n"
