"""The FLC part of the workbench page (viser): a fuzzy controller's designer.

Load a shipped controller or upload an FCL/FIS/FLL file; every variable's terms are plotted,
the rules listed; a slider per input shows the outputs (``Controller.evaluate``, what ``flc
eval`` prints), the rules that fire and their degrees, live; the control surface of any two
inputs (the others held at their sliders); edit a term's parameters or a rule and the plots
and surface follow; save as FCL, FIS or FLL (into the work folder or as a download); compile
and show the evaluator and its measured error. A rejected file or edit gives a notification
and keeps the controller as it was.
"""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np

from fuzzyarm.infra.errors import FuzzyarmError, InputError
from fuzzyarm.ui import flc
from fuzzyarm.ui.files import inside
from fuzzyarm.ui.page import notify, read_upload

NONE = "(none)"
PALETTE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf")


class FlcPage:
    """The FLC tab: built inside the current GUI container of ``server``."""

    def __init__(self, server, workdir: Path, initial: str = "fikm_element") -> None:
        self.server, self.workdir = server, Path(workdir)
        self.lock = threading.RLock()
        self.ctl = flc.load_shipped(initial)
        self.source = initial
        self.evaluation: flc.Evaluation | None = None
        self._sliders: dict = {}
        self._plots: list = []
        self._compile_worker: threading.Thread | None = None
        self._build_panel(initial)
        self._rebuild()

    # ---- building -----------------------------------------------------------------------------
    def _build_panel(self, initial: str) -> None:
        gui = self.server.gui
        with gui.add_folder("Controller"):
            self.shipped = gui.add_dropdown("Shipped", (*flc.SHIPPED, NONE),
                                            initial_value=initial)
            self.upload = gui.add_upload_button("Upload .fcl/.fis/.fll", icon="upload")
            self.summary = gui.add_markdown("")
        self.inputs_folder = gui.add_folder("Inputs (live)")
        with self.inputs_folder:
            self.output_text = gui.add_markdown("")
            self.fired = gui.add_markdown("")
        with gui.add_folder("Control surface"):
            self.surface_x = gui.add_dropdown("x input", ("-",))
            self.surface_y = gui.add_dropdown("y input", ("-",))
            self.surface_out = gui.add_dropdown("Output", ("-",))
            self.surface = gui.add_image(np.full((8, 8, 3), 255, np.uint8), format="png")
        self.terms_folder = gui.add_folder("Terms", expand_by_default=False)
        with gui.add_folder("Rules", expand_by_default=False):
            self.rules = gui.add_markdown("")
        with gui.add_folder("Edit", expand_by_default=False):
            self.edit_var = gui.add_dropdown("Variable", ("-",))
            self.edit_term = gui.add_dropdown("Term", ("-",))
            self.term_kind = gui.add_markdown("")
            self.term_params = gui.add_text("Parameters", "")
            self.apply_term = gui.add_button("Apply term")
            self.rule_number = gui.add_number("Rule number", 1, min=1, step=1)
            self.rule_text = gui.add_text("Rule", "", multiline=True,
                                          hint="IF … THEN …; empty: delete the rule; the "
                                               "number after the last: a new rule")
            self.apply_rule = gui.add_button("Apply rule")
        with gui.add_folder("Save and compile", expand_by_default=False):
            self.format = gui.add_dropdown("Format", tuple(flc.FORMATS), initial_value=".fcl")
            self.save_name = gui.add_text("File name", "controller.fcl")
            self.save_button = gui.add_button("Save in work folder", icon="device-floppy")
            self.download = gui.add_button("Download", icon="download")
            self.resolution = gui.add_number("Table points per input", 201, min=2, step=1)
            self.compile_button = gui.add_button("Compile")
            self.compiled = gui.add_markdown("")
        self.shipped.on_update(self._on_shipped)
        self.upload.on_upload(self._on_upload)
        for dropdown in (self.surface_x, self.surface_y, self.surface_out):
            dropdown.on_update(self._on_surface_choice)
        self.edit_var.on_update(self._on_edit_var)
        self.edit_term.on_update(self._on_edit_term)
        self.apply_term.on_click(self._on_apply_term)
        self.rule_number.on_update(self._on_rule_number)
        self.apply_rule.on_click(self._on_apply_rule)
        self.format.on_update(self._on_format)
        self.save_button.on_click(self._on_save)
        self.download.on_click(self._on_download)
        self.compile_button.on_click(self._on_compile)

    # ---- the controller -----------------------------------------------------------------------
    def set_controller(self, ctl, source: str) -> None:
        """Show ``ctl`` (loaded from ``source``): new sliders, plots and surface."""
        with self.lock:
            self.ctl, self.source = ctl, source
            self._rebuild()

    def _rebuild(self) -> None:
        """Widgets that depend on the controller's variables, rebuilt."""
        ctl, gui = self.ctl, self.server.gui
        with self.server.atomic():
            for slider in self._sliders.values():
                slider.remove()
            self._sliders = {}
            with self.inputs_folder:
                for k, var in enumerate(ctl.inputs):
                    lo, hi = var.range
                    slider = gui.add_slider(var.name, lo, hi, (hi - lo) / 200, flc.centre(var),
                                            order=k)
                    slider.on_update(self._on_slider)
                    self._sliders[var.name] = slider
            names = list(ctl.input_names)
            self.surface_x.options = names
            self.surface_x.value = names[0]
            self.surface_y.options = [*names, NONE]
            self.surface_y.value = names[1] if len(names) > 1 else NONE
            self.surface_out.options = list(ctl.output_names)
            self.surface_out.value = ctl.output_names[0]
            variables = [v.name for v in ctl.inputs + ctl.outputs]
            self.edit_var.options = variables
            self.edit_var.value = variables[0]
            self._fill_terms()
            self.rule_number.max = len(ctl.rules) + 1
            self.rule_number.value = 1
            self.rule_text.value = str(ctl.rules[0]) if ctl.rules else ""
            self.compiled.content = ""
        self._refresh_definition()

    def _refresh_definition(self) -> None:
        """After a load or an edit: summary, term plots, rules, outputs, surface."""
        ctl = self.ctl
        plan = ctl.plan()
        path = "general (rule by rule)" if plan.general_reason else "fast (vectorised)"
        self.summary.content = (
            f"**{ctl.name}** from `{self.source}`  \n{len(ctl.inputs)} inputs "
            f"({', '.join(ctl.input_names)}), {len(ctl.outputs)} outputs "
            f"({', '.join(ctl.output_names)}), {len(ctl.rules)} rules; evaluator: {path}")
        self._plot_terms()
        self._evaluate()
        self._draw_surface()

    def _plot_terms(self) -> None:
        import viser

        gui = self.server.gui
        for plot in self._plots:
            plot.remove()
        self._plots = []
        with self.terms_folder:
            for var in self.ctl.inputs + self.ctl.outputs:
                x, curves = flc.term_curves(var)
                if not curves:
                    self._plots.append(gui.add_markdown(
                        f"`{var.name}`: {', '.join(var.term_names)} (no membership functions)"))
                    continue
                series = [viser.uplot.Series(label=var.name)] + [
                    viser.uplot.Series(label=name, stroke=PALETTE[k % len(PALETTE)], width=2)
                    for k, name in enumerate(curves)]
                self._plots.append(gui.add_uplot(
                    (x, *curves.values()), tuple(series), title=var.name, aspect=2.2,
                    scales={"x": viser.uplot.Scale(time=False, auto=True),
                            "y": viser.uplot.Scale(auto=False, range=(0.0, 1.05))}))

    def inputs(self) -> dict[str, float]:
        """The sliders' values {input: value}."""
        return {name: float(s.value) for name, s in self._sliders.items()}

    def _evaluate(self) -> None:
        """Outputs and fired rules at the sliders' point."""
        with self.lock:
            ctl = self.ctl
            try:
                ev = flc.evaluate(ctl, self.inputs())
            except FuzzyarmError as exc:
                self.output_text.content = f"cannot evaluate: {exc}"
                return
            self.evaluation = ev
        self.output_text.content = "  \n".join(
            f"**{name} = {value:.12g}**" for name, value in ev.outputs.items())
        lines = flc.rule_lines(ctl)
        if ev.degrees is None:
            self.fired.content = f"rule degrees: not available ({ev.reason})"
        else:
            fired = ev.fired()
            rows = [f"| {k + 1} | {d:.4f} | {lines[k]} |" for k, d in fired[:12]]
            more = f"\n\n… and {len(fired) - 12} more" if len(fired) > 12 else ""
            self.fired.content = ("| rule | degree | |\n|---|---|---|\n" + "\n".join(rows) + more
                                  if rows else "no rule fires (the outputs' defaults apply)")
        degrees = ev.degrees
        self.rules.content = "| # | rule | degree |\n|---|---|---|\n" + "\n".join(
            f"| {k + 1} | {line} | {'–' if degrees is None else f'{degrees[k]:.3f}'} |"
            for k, line in enumerate(lines))

    def _draw_surface(self) -> None:
        ctl = self.ctl
        x, y, out = self.surface_x.value, self.surface_y.value, self.surface_out.value
        if x not in ctl.input_names or out not in ctl.output_names:
            return
        y = None if y == NONE or len(ctl.input_names) == 1 else y
        try:
            xs, ys, values = flc.surface(ctl, x, y, out, self.inputs())
        except FuzzyarmError as exc:
            self.surface.image = np.full((8, 8, 3), 255, np.uint8)
            notify(None, "Surface", str(exc))
            return
        if ys is None:  # one input: the control curve, as a picture of the same size
            ys = np.array([0.0, 1.0])
            values = np.vstack([values, values])
            title, y_label = f"{ctl.name}: {out}({x})", ""
        else:
            held = {n: v for n, v in self.inputs().items() if n not in (x, y)}
            title = f"{ctl.name}: {out}" + (
                " (" + ", ".join(f"{n} = {v:.3g}" for n, v in held.items()) + ")" if held
                else "")
            y_label = y
        self.surface.image = flc.surface_image(xs, ys, values, x, y_label, title)

    # ---- callbacks ----------------------------------------------------------------------------
    def _on_shipped(self, event) -> None:
        if event.client_id is None or self.shipped.value == NONE:
            return
        try:
            ctl = flc.load_shipped(self.shipped.value)
        except FuzzyarmError as exc:
            notify(event.client, "Controller", str(exc))
            return
        self.set_controller(ctl, self.shipped.value)

    def _on_upload(self, event) -> None:
        ctl = read_upload(event, flc.load_upload, "Controller")
        if ctl is None:
            return
        name = event.target.value.name
        self.shipped.value = NONE
        self.set_controller(ctl, name)
        notify(event.client, "Controller loaded", f"{ctl.name} from {name}", "green")

    def _on_slider(self, event) -> None:
        self._evaluate()
        x, y = self.surface_x.value, self.surface_y.value
        if event.target.label not in (x, y) and len(self._sliders) > 2:
            self._draw_surface()  # a held input moved

    def _on_surface_choice(self, event) -> None:
        if event.client_id is not None:
            self._draw_surface()

    def _fill_terms(self) -> None:
        var = self.ctl.variable(self.edit_var.value)
        self.edit_term.options = list(var.term_names)
        self.edit_term.value = var.term_names[0]
        self._show_term()

    def _show_term(self) -> None:
        try:
            mf = self.ctl.variable(self.edit_var.value).term(self.edit_term.value).mf
        except FuzzyarmError:
            return
        self.term_kind.content = f"`{flc.term_kind(mf)}`"
        self.term_params.value = flc.term_text(mf)

    def _on_edit_var(self, event) -> None:
        if event.client_id is not None:
            self._fill_terms()

    def _on_edit_term(self, event) -> None:
        if event.client_id is not None:
            self._show_term()

    def _on_apply_term(self, event) -> None:
        with self.lock:
            try:
                ctl = flc.with_term(self.ctl, self.edit_var.value, self.edit_term.value,
                                    self.term_params.value)
            except FuzzyarmError as exc:
                notify(event.client, "Term not changed", str(exc))
                return
            self.ctl = ctl
            self.source = f"{self.source} (edited)" if "edited" not in self.source \
                else self.source
        self._refresh_definition()
        notify(event.client, "Term changed", f"{self.edit_var.value} / {self.edit_term.value}",
               "green")

    def _on_rule_number(self, event) -> None:
        if event.client_id is None:
            return
        k = int(self.rule_number.value) - 1
        rules = self.ctl.rules
        self.rule_text.value = str(rules[k]) if 0 <= k < len(rules) else ""

    def _on_apply_rule(self, event) -> None:
        with self.lock:
            try:
                number = int(self.rule_number.value)
                if number != self.rule_number.value:
                    raise InputError("rule number: a whole number")
                ctl = flc.with_rule(self.ctl, number - 1, self.rule_text.value)
            except (FuzzyarmError, TypeError, ValueError) as exc:
                notify(event.client, "Rule not changed", str(exc))
                return
            self.ctl = ctl
            if "edited" not in self.source:
                self.source = f"{self.source} (edited)"
            self.rule_number.max = len(ctl.rules) + 1
        self._refresh_definition()
        notify(event.client, "Rules changed", f"{len(self.ctl.rules)} rules", "green")

    def _on_format(self, _event) -> None:
        stem = Path(self.save_name.value).stem or self.ctl.name
        self.save_name.value = f"{stem}{self.format.value}"

    def _text(self, client, suffix: str) -> str | None:
        try:
            return flc.dumps(self.ctl, suffix)
        except FuzzyarmError as exc:
            notify(client, "Save", f"{suffix} cannot hold this controller: {exc}")
            return None

    def _on_save(self, event) -> None:
        try:
            path = inside(self.workdir, self.save_name.value, tuple(flc.FORMATS))
        except FuzzyarmError as exc:
            notify(event.client, "Save", str(exc))
            return
        text = self._text(event.client, path.suffix.lower())
        if text is None:
            return
        from fuzzyarm.infra.files import atomic_write

        try:
            atomic_write(path, text)
        except OSError as exc:
            notify(event.client, "Save", f"cannot write {path.name} ({exc.strerror})")
            return
        notify(event.client, "Saved", f"{path.name} in the work folder", "green")

    def _on_download(self, event) -> None:
        name = Path(self.save_name.value).name or f"{self.ctl.name}.fcl"
        text = self._text(event.client, Path(name).suffix.lower())
        if text is not None:
            event.client.send_file_download(name, text.encode("utf-8"))

    def _on_compile(self, event) -> None:
        if self._compile_worker is not None and self._compile_worker.is_alive():
            notify(event.client, "Compile", "already compiling", "yellow")
            return
        try:
            resolution = int(self.resolution.value)
        except (TypeError, ValueError):
            notify(event.client, "Compile", "table points: a whole number")
            return
        ctl = self.ctl
        self.compiled.content = "compiling …"

        def work() -> None:
            try:
                info = flc.compile_summary(ctl, resolution)
            except FuzzyarmError as exc:
                self.compiled.content = f"not compiled: {exc}"
                notify(event.client, "Compile", str(exc))
                return
            grid = " × ".join(f"{n} {k}" for n, k in info["grid"].items())
            kind = "multilinear (exact)" if info["exact"] else f"lookup table ({info['reason']})"
            self.compiled.content = (f"evaluator: {kind}  \ngrid: {grid} points  \n"
                                     f"**max error {info['max_error']:.3g}** (measured against "
                                     f"the interpreter)  \nmemory: {info['memory_bytes']} bytes")

        self._compile_worker = threading.Thread(target=work, name="ui-compile", daemon=True)
        self._compile_worker.start()
