"""Write docs/foxglove/rotormj.json, the Foxglove layout for rotormj's run-up logs.

Run with the Foxglove SDK installed (the `test` extra): ``python docs/foxglove/make_layout.py``.
The layout: the 3D view of /rotor/scene (the whirling machine), the 1x amplitude and phase of
the impeller and the bearings against speed (/rotor/orbit), the impeller's orbit (Plot panel,
XY), speed against time and the log.  Station names are those of the built-in reference pump
(impeller, ib, ob); edit the paths for other cases.
"""

import json
import warnings
from pathlib import Path

warnings.simplefilter("ignore", DeprecationWarning)
import foxglove.layouts as L  # noqa: E402

STATIONS = ("impeller", "ib", "ob")
ORBIT = "/rotor/orbit"


def st(name, field):
    return f'{ORBIT}.stations[:]{{name=="{name}"}}.{field}'


def bode(field, title, unit):
    paths = [L.PlotSeries(value=st(s, f"{d}_1x_{field}"), label=f"{s}.{d} 1x ({unit})", enabled=True)
             for s in STATIONS for d in ("y", "z")]
    return L.PlotPanel(title=title, config=L.PlotConfig(
        paths=paths, x_axis_val="custom", x_axis_path=L.PlotXAxisPath(value=f"{ORBIT}.speed_rpm", enabled=True),
        x_axis_label="speed (rpm)", y_axis_label=unit, show_legend=True))


three_d = L.ThreeDeePanel(title="machine (deflection scaled, see the title)", config=L.ThreeDeeConfig(
    topics={"/rotor/scene": L.BaseRendererSceneUpdateTopicSettings(visible=True)},
    follow_tf="rotor", camera_state=L.ThreeDeeCameraState(distance=3.5, phi=60, theta_offset=30,
                                                          target=(0.9, 0.0, 0.0), perspective=True)))
orbit = L.PlotPanel(title="impeller orbit, last revolution (um)", config=L.PlotConfig(
    paths=[L.PlotSeries(value=st("impeller", "z_um[:]"), label="impeller z (um)", enabled=True)],
    x_axis_val="currentCustom", x_axis_path=L.PlotXAxisPath(value=st("impeller", "y_um[:]"), enabled=True),
    x_axis_label="y (um)", y_axis_label="z (um)"))
speed = L.PlotPanel(title="speed (rpm)", config=L.PlotConfig(
    paths=[L.PlotSeries(value="/rotor/state.speed_rpm", label="speed (rpm)", enabled=True)]))
log = L.LogPanel(title="log", config=L.LogConfig(topic_to_render="/rotor/log"))

layout = L.Layout(content=L.SplitContainer(direction="row", items=[
    L.SplitItem(proportion=1.2, content=L.SplitContainer(direction="column", items=[
        L.SplitItem(proportion=2, content=three_d), L.SplitItem(proportion=1, content=orbit)])),
    L.SplitItem(proportion=1, content=L.SplitContainer(direction="column", items=[
        L.SplitItem(content=bode("um", "1x amplitude against speed", "um 0-peak")),
        L.SplitItem(content=bode("phase_deg", "1x phase against speed", "deg")),
        L.SplitItem(proportion=0.6, content=speed), L.SplitItem(proportion=0.4, content=log)])),
]))

out = Path(__file__).with_name("rotormj.json")
out.write_text(json.dumps(json.loads(layout.to_json()), indent=2) + "\n")
print(out)
