"""numba compiler pipeline of the RK4 kernel: inlined pieces without reference counting.

numba inlines a function marked ``inline="always"`` by copying its IR into the caller with one
assignment per argument (``param = caller_var``); an assignment of an array increfs it and its
last use decrefs it, with atomic instructions, in the kernel's inner loop. This pipeline adds
one pass after the inlining that forwards every such copy: a variable assigned once from a
variable assigned once is replaced by that variable, so the kernel lowers as if its pieces had
been written out in it (same numba IR, no reference counting inside the loop).

numba's on-disk cache stamps a kernel by its own source file only (``model.py``), not by this
one: after a change here, touch ``model.py`` (or clear its ``__pycache__``), or every machine
with a cache keeps running the kernel the old pass compiled.
"""

from __future__ import annotations

from typing import Any

try:  # numba's compiler-pipeline API: documented, but its module layout may move in a release
    from numba.core import ir
    from numba.core.compiler import CompilerBase, DefaultPassBuilder
    from numba.core.compiler_machinery import FunctionPass, register_pass
    from numba.core.ir_utils import build_definitions, replace_vars
    from numba.core.untyped_passes import InlineInlinables
except (ImportError, AttributeError):  # pragma: no cover - depends on the installed numba
    CompilerBase = FunctionPass = None  # type: ignore[assignment,misc]


if FunctionPass is not None:

    @register_pass(mutates_CFG=False, analysis_only=False)
    class ForwardSingleCopies(FunctionPass):
        """Replace ``a = b`` (both variables assigned exactly once) by uses of ``b``."""

        _name = "bearingdiag_forward_single_copies"

        def __init__(self) -> None:
            FunctionPass.__init__(self)

        def run_pass(self, state) -> bool:
            """Forward the copies; returns whether the IR changed."""
            blocks = state.func_ir.blocks
            defs = build_definitions(blocks)
            forward: dict[str, ir.Var] = {}
            for block in blocks.values():
                body = []
                for stmt in block.body:
                    if (
                        isinstance(stmt, ir.Assign)
                        and isinstance(stmt.value, ir.Var)
                        and len(defs[stmt.target.name]) == 1
                        and len(defs[stmt.value.name]) == 1
                    ):
                        forward[stmt.target.name] = stmt.value
                    else:
                        body.append(stmt)
                block.body = body
            if forward:
                replace_vars(blocks, forward)
                state.func_ir._definitions = build_definitions(blocks)
            return bool(forward)

    class InlinedKernelCompiler(CompilerBase):
        """numba's nopython pipeline with :class:`ForwardSingleCopies` after the inlining pass."""

        def define_pipelines(self) -> list:
            """The one pipeline."""
            pm = DefaultPassBuilder.define_nopython_pipeline(self.state)
            pm.add_pass_after(ForwardSingleCopies, InlineInlinables)
            pm.finalize()
            return [pm]


#: the keyword arguments of the kernel's ``njit``: numba's default pipeline where this numba
#: lacks the API above (the same results, the kernel a few times slower: reference counting
#: in its loop), else the pipeline with the forwarding pass
KERNEL_PIPELINE: dict[str, Any] = (
    {} if FunctionPass is None else {"pipeline_class": InlinedKernelCompiler}
)
