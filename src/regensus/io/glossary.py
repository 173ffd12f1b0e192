"""The one glossary of output names: every quantity regensus reports, its unit and what it is.

Results, ``--json``, CSV headers, ``to_xarray`` and the exploration stores all use these names,
whatever the model. Totals carry the paper's symbols (``p_cs``, ``p_ct``, ``p_out``, ``p_load``,
``p_in``, ``eta``); per-element values sit in ``power[element]``. "Body" is the model's comfort
coordinate (:attr:`regensus.model.VehicleModel.comfort_dof`): the body of the quarter car and
the centre of mass of the half and full cars, the seat of a model with one. "Tire" figures of a
vehicle are those of its worst tire, "stroke" those of its largest suspension stroke; each
tire's and suspension's own are in the labelled views.
"""

from __future__ import annotations

__all__ = ["OUTPUTS", "unit", "long_name"]

#: name -> (unit, long name)
OUTPUTS: dict[str, tuple[str, str]] = {
    # excitation
    "frequency": ("Hz", "excitation frequency"),
    "amplitude": ("m", "road amplitude Z"),
    "speed": ("m/s", "vehicle speed"),
    "gd0": ("m^3", "road roughness G_d(n0) (ISO 8608)"),
    "waviness": ("1", "ISO 8608 waviness w"),
    "band": ("Hz", "frequency band of the spectral integration"),
    "spatial_band": ("cycles/m", "band of spatial frequency of the ISO 8608 fit"),
    # powers: totals of every element of a kind
    "p_cs": ("W", "mean power of the hydraulic dampers"),
    "p_ct": ("W", "mean power of the tires' damping"),
    "p_out": ("W", "mean mechanical power taken by the motors"),
    "p_electric": ("W", "mean electrical power of the motors (k_e / k_f of p_out)"),
    "p_load": ("W", "mean power delivered to the motors' loads R_L"),
    "p_coil": ("W", "mean Joule heat in the motors' coils R_m"),
    "p_conversion": ("W", "mean electromechanical conversion loss (p_out - p_electric)"),
    "p_in": ("W", "mean power the road delivers"),
    "eta": ("1", "energy efficiency: motors over all dissipation, p_out / (p_cs + p_ct + p_out)"),
    "eta_load": ("1", "share of the dissipation reaching the loads, p_load / (p_cs + p_ct + "
                      "p_out)"),
    "power": ("W", "mean power of the element"),
    "road_power": ("W", "mean power the road delivers at the wheel"),
    # comfort, road holding, stroke
    "body_acc_peak": ("m/s^2", "acceleration amplitude at the comfort coordinate"),
    "body_acc_rms": ("m/s^2", "RMS acceleration at the comfort coordinate"),
    "body_acc_wk_rms": ("m/s^2", "W_k-weighted RMS acceleration at the comfort coordinate "
                                 "(ISO 2631-1)"),
    "tire_load_peak": ("N", "dynamic load amplitude of the worst tire, k_t (z_t - z_g)"),
    "tire_load_rms": ("N", "RMS dynamic load of the worst tire"),
    "tire_force_peak": ("N", "dynamic force amplitude of the worst tire (spring and damping)"),
    "tire_force_rms": ("N", "RMS dynamic force of the worst tire (spring and damping)"),
    "tire_load_ratio": ("1", "worst tire's RMS dynamic load over its static load"),
    "static_wheel_load": ("N", "static load of the wheel on the road"),
    "lift_off": ("1", "a wheel leaves the road: its dynamic force reaches its static load"),
    "lift_off_probability": ("1", "probability that the worst tire's wheel leaves the road"),
    "stroke_peak": ("m", "largest suspension stroke amplitude"),
    "stroke_rms": ("m", "largest RMS suspension stroke"),
    "stroke_velocity_rms": ("m/s", "largest RMS suspension stroke velocity"),
    "displacement": ("m or rad (dof_unit)", "displacement amplitude of the coordinate"),
    "acceleration": ("m/s^2 or rad/s^2 (dof_unit)", "acceleration amplitude of the coordinate"),
    "acceleration_rms": ("m/s^2 or rad/s^2 (dof_unit)", "RMS acceleration of the coordinate"),
    "tire_load": ("N", "dynamic load of the tire"),
    "tire_force": ("N", "dynamic force of the tire (spring and damping)"),
    "stroke": ("m", "suspension stroke"),
    "c_t": ("N·s/m", "tire damping c_t = alpha f^beta"),
    "c_eq": ("N·s/m", "equivalent motor damping k_e k_f / (R_m + R_L)"),
    # time domain and energy books
    "vdv": ("m/s^1.75", "vibration dose value at the comfort coordinate (ISO 2631-1)"),
    "crest_factor": ("1", "crest factor of the W_k-weighted comfort acceleration"),
    "e_in": ("J", "energy the road delivers"),
    "e_cs": ("J", "energy of the hydraulic dampers"),
    "e_ct": ("J", "energy of the tires' damping"),
    "e_out": ("J", "mechanical energy taken by the motors"),
    "e_electric": ("J", "electrical energy of the motors"),
    "e_joule": ("J", "Joule heat in the coils and loads"),
    "e_load": ("J", "energy delivered to the loads R_L"),
    "stored_change": ("J", "change of the kinetic and elastic energy"),
    "magnetic_change": ("J", "change of the coils' magnetic energy"),
    "balance_residual": ("J", "e_in - e_cs - e_ct - e_out - stored_change"),
    "electrical_residual": ("J", "(k_e / k_f) e_out - e_joule - magnetic_change"),
    "harvested_energy": ("J", "energy harvested: stored in the supercapacitors, or delivered "
                              "to the loads R_L when the motors work into resistors"),
    "load_recovery": ("1", "share of the road's energy reaching the loads or the "
                           "supercapacitors, p_load / p_in"),
    "cap_voltage_rms": ("V", "RMS supercapacitor terminal voltage"),
    "cap_voltage_end": ("V", "supercapacitor voltage at the end of the run (mean of the "
                             "motors')"),
    "energy_balance": ("1", "worst relative residual of the energy books"),
    # benches and trips
    "current_rms": ("A", "RMS motor current"),
    "voltage_rms": ("V", "RMS voltage across the motor's load R_L"),
    "power_mean": ("W", "mean power into the motor's load R_L"),
    "body_acc_rms_linear": ("m/s^2", "the linear model's RMS acceleration at the comfort "
                                     "coordinate at a bench point (no rectifier)"),
    "tire_load_rms_linear": ("N", "the linear model's RMS dynamic load of the worst tire at a "
                                  "bench point"),
    "emf_rms_linear": ("V", "the linear model's RMS motor EMF at a bench point, k_e times the "
                            "RMS stroke velocity (mean of the motors')"),
    "body_acc_rms_mean": ("m/s^2", "mean over the bench's points of the RMS acceleration at "
                                   "the comfort coordinate"),
    "tire_load_rms_mean": ("N", "mean over the bench's points of the worst tire's RMS dynamic "
                                "load"),
    "cap_voltage_rms_mean": ("V", "mean over the bench's points of the RMS supercapacitor "
                                  "voltage"),
    "energy_motor": ("J", "mechanical energy taken by the motors over the trip"),
    "energy_load": ("J", "energy delivered to the motors' loads R_L over the trip"),
    "peak_motor_power": ("W", "largest instantaneous mechanical power of the motors"),
    "lift_off_time": ("s", "time during which a wheel is off the road"),
    # controlled motors
    "e_storage": ("J", "energy the converters put into the storage (negative: drawn from it)"),
    "p_storage": ("W", "mean power into the storage"),
    "e_coil": ("J", "Joule heat in the motors' coils R_m"),
    "e_conversion": ("J", "electromechanical conversion loss, (k_f - k_e) i v integrated"),
    "e_converter": ("J", "energy lost in the converters"),
    "books_residual": ("J", "e_in - dampers - tires - coils - conversion - converter - storage "
                            "- stored_change"),
    "books_relative": ("1", "books_residual over the energy throughput"),
    "peak_current": ("A", "largest motor current"),
    "peak_electric_power": ("W", "largest terminal power of a motor at a sample"),
    "min_electric_power": ("W", "lowest terminal power of a motor at a sample (>= 0 when "
                                "semi-active)"),
    "min_electric_power_step_end": ("W", "lowest terminal power of a motor at a step's end, "
                                         "under the current held through the step"),
    "min_step_energy": ("J", "lowest terminal energy of one control step"),
    "control_rate": ("Hz", "samples per second of the controller"),
    # design
    "objective": ("1", "objective value J"),
    "violation": ("1", "summed relative excess over the constraint limits"),
    "gap": ("1", "relative gap of the objective to the exact optimum's"),
    "feasible": ("1", "the constraints hold"),
    "at_bound": ("1", "the optimum sits on a bound"),
}


def unit(name: str) -> str:
    """The unit of an output name (``""`` when the glossary does not know it)."""
    return OUTPUTS.get(name, ("", ""))[0]


def long_name(name: str) -> str:
    """What an output is, in words: the glossary's; for a name it does not know, the name's
    words (``air_time`` -> ``air time``); for one element's (``tire_load_rms.tire_front``),
    the figure's words and the element."""
    base, _, where = name.partition(".")
    words = OUTPUTS[base][1] if base in OUTPUTS else base.replace("_", " ")
    return f"{words} ({where})" if where else words
