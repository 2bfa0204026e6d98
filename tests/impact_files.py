"""Support FRF files written the way a test system writes them (pyuff directly, not rotormj).

Node numbers instead of names, transducers mounted in the negative direction (negative
direction codes, samples sign-flipped as the analyser records them), accelerance in mm/s^2/N
with a dataset 164 that says so, lines from 2 Hz, proportional complex noise, and a
coherence record per FRF in the same file.
"""

from __future__ import annotations

import numpy as np
import pyuff

from rotormj.frf.core import FRF

DIR_CODE = {"y": 2, "z": 3}


def noisy(h: np.ndarray, level: float, rng: np.random.Generator) -> np.ndarray:
    """Proportional complex noise: h (1 + level (n1 + j n2) / sqrt 2), n ~ N(0, 1)."""
    n = (rng.standard_normal(h.shape) + 1j * rng.standard_normal(h.shape)) / np.sqrt(2)
    return h * (1 + level * n)


def write_test_system_uff(path, frf: FRF, nodes: dict, *, pairs=None, negative=(), kind="accelerance",
                          length_factor=1000.0, g_units=False, coherence=True):
    """Write ``frf`` (receptance, SI; labels ``<station>.<y|z>``) as a test system would.

    Parameters
    ----------
    nodes : dict station -> node number
    pairs : list of (out, in) labels to write (default all)
    negative : labels whose transducer/excitation points in the negative direction
    kind : "accelerance" (ordinate type 12), "mobility" (11) or "receptance" (8)
    length_factor : dataset 164 length factor (1000: mm)
    g_units : accelerance in g/N (ordinate label "g"), not length units
    """
    assert frf.kind == "receptance"
    jw = 1j * 2 * np.pi * frf.freq_hz
    conv = {"receptance": 1.0, "mobility": jw, "accelerance": jw**2}[kind]
    spec = {"receptance": 8, "mobility": 11, "accelerance": 12}[kind]
    lab_units = {"receptance": "mm", "mobility": "mm/s", "accelerance": "mm/s^2"}[kind]
    sets = [{"type": 151, "model_name": "support", "description": "impact test", "db_app": "TestLab",
             "date_db_created": "01-Jan-26", "time_db_created": "12:00:00", "version_db1": 1, "version_db2": 1,
             "file_type": 0, "date_db_saved": "01-Jan-26", "time_db_saved": "12:00:00", "program": "TestLab",
             "date_file_written": "01-Jan-26", "time_file_written": "12:00:00"},
            {"type": 164, "units_code": 5 if length_factor == 1000.0 else 1, "units_description": "mm_N",
             "temp_mode": 1, "length": length_factor, "force": 1.0, "temp": 1.0, "temp_offset": 273.15}]
    if pairs is None:
        pairs = [(o, i) for o in frf.outputs for i in frf.inputs]
    x = np.array(frf.freq_hz, dtype=float)
    for o, i in pairs:
        so, do = o.rsplit(".", 1)
        si, di = i.rsplit(".", 1)
        sgn = (-1 if o in negative else 1) * (-1 if i in negative else 1)
        v = frf.values(o, i) * conv * sgn
        if g_units:
            v = v / 9.80665
            olab = "g"
        else:
            v = v * length_factor
            olab = lab_units
        common = dict(binary=0, func_type=4, ver_num=0, load_case_id=0,
                      rsp_ent_name="PT", rsp_node=nodes[so], rsp_dir=DIR_CODE[do] * (-1 if o in negative else 1),
                      ref_ent_name="PT", ref_node=nodes[si], ref_dir=DIR_CODE[di] * (-1 if i in negative else 1),
                      abscissa_spacing=1, abscissa_spec_data_type=18, abscissa_axis_units_lab="Hz",
                      orddenom_spec_data_type=13, orddenom_axis_units_lab="N", x=x)
        sets.append(pyuff.prepare_58(id1=f"FRF {nodes[so]}:{o[-1]} / {nodes[si]}:{i[-1]}", id2="H1", id3="NONE",
                                     id4="NONE", id5="NONE", ordinate_spec_data_type=spec,
                                     ordinate_axis_units_lab=olab, data=v.astype(complex), **common))
        if coherence:
            coh = np.clip(0.98 + 0.01 * np.cos(x / 40.0), 0, 1)
            sets.append(pyuff.prepare_58(id1="Coherence", id2="NONE", id3="NONE", id4="NONE", id5="NONE",
                                         **{**common, "func_type": 6}, ordinate_spec_data_type=0,
                                         ordinate_axis_units_lab="", data=coh.astype(float)))
    pyuff.UFF(str(path)).write_sets(sets, mode="overwrite")
    return path
