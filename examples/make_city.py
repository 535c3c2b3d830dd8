#!/usr/bin/env python3
"""make_city.py: writes examples/city.json, the paper-like city (see examples/README.md).

Heads at the operating point are round numbers; the coefficients of the storage/tank outlet pipes
and the junction demands are derived here so that the operating point is an exact steady state
(every storage, tank and junction balanced). The junction heads are then left out of city.json:
nashgrid recovers them with its steady-state solve.
"""
import json
import math
import os
import sys

# Time scale: detection comes after tau = T / m = 5 s / 100..700 connections, 7 to 50 ms, so the
# dynamics are fast: inertia in per-unit seconds (M = 2H / omega_s), small storage capacities.
TUNE = json.loads(os.environ.get("NG_CITY_TUNE", "{}"))
M_SCALE = TUNE.get("m_scale", 0.02)  # multiplies the inertias below
D_SCALE = TUNE.get("d_scale", 0.5)  # multiplies the dampings below
R_GAS = TUNE.get("r_gas", 0.08)  # gas storage capacity (charging ratio)
R_WATER = TUNE.get("r_water", 0.1)  # water tank capacity
HEAT_RATE = TUNE.get("heat_rate", 6.0)  # gas-fired generators: power per unit fuel flow
PPF_WATER = TUNE.get("ppf_water", 3.0)  # all generators: power per unit cooling water

E_W = 1 / 1.85  # water pipe exponent (paper eq. 6)


def gas_q(c, hf, ht):
    return math.copysign(c * math.sqrt(abs(hf * hf - ht * ht)), hf * hf - ht * ht)


def water_q(c, hf, ht, e=E_W):
    return math.copysign(c * abs(hf - ht) ** e, hf - ht)


def comp_q(p, k1, k2, alpha, hf, ht):
    r = max(hf, ht) / min(hf, ht)
    return math.copysign(p / (k2 - k1 * r ** alpha), hf - ht)


# Gas: per subsystem a source -> storage -> junction chain; a compressor feeds NG2 from NG1.
gas_heads = {"gw1": 70.0, "gs1": 60.0, "gj1": 55.0, "gw2": 60.0, "gs2": 50.0, "gj2": 45.0}
comp = dict(power=2.0, k1=0.4, k2=3.0, alpha=0.25)
qc = comp_q(comp["power"], comp["k1"], comp["k2"], comp["alpha"], gas_heads["gj1"], gas_heads["gj2"])
gas_in1 = gas_q(0.05, 70.0, 60.0)
gas_in2 = gas_q(0.05, 60.0, 50.0)
c_s1 = gas_in1 / math.sqrt(60.0**2 - 55.0**2)  # storage outlet balances its inlet
c_s2 = gas_in2 / math.sqrt(50.0**2 - 45.0**2)
d_gj1 = gas_in1 - qc
d_gj2 = gas_in2 + qc

# Water: per subsystem a reservoir -> tank -> junction chain and a junction -> junction pipe.
w = {"wr1": 40.0, "wt1": 36.0, "wj1": 33.0, "wr2": 38.0, "wt2": 34.0, "wj2": 31.0}
w_in1 = water_q(1.2, 40.0, 36.0)
w_in2 = water_q(1.2, 38.0, 34.0)
c_t1 = w_in1 / (3.0**E_W)
c_t2 = w_in2 / (3.0**E_W)
q_12 = water_q(0.3, 33.0, 31.0)
d_wj1 = w_in1 - q_12
d_wj2 = w_in2 + q_12

city = {
    "components": {
        "power": {
            "buses": [
                {"id": "b1", "subsystem": "E1"},
                {"id": "b2", "subsystem": "E1"},
                {"id": "b3", "subsystem": "E2"},
                {"id": "b4", "subsystem": "E2"},
            ],
            "generators": [
                {"id": "G1", "bus": "b1", "inertia": 4.0 * M_SCALE, "damping": 1.5 * D_SCALE, "reactance": 0.25,
                 "cost_angle": 1.0, "cost_speed": 2.0,
                 "gas": {"node": "gj1", "intake": 0.5, "heat_rate": HEAT_RATE},
                 "water": {"node": "wj1", "intake": 0.3, "power_per_flow": PPF_WATER}},
                {"id": "G2", "bus": "b2", "inertia": 5.0 * M_SCALE, "damping": 2.0 * D_SCALE, "reactance": 0.2,
                 "cost_angle": 0.8, "cost_speed": 1.6,
                 "water": {"node": "wj1", "intake": 0.3, "power_per_flow": PPF_WATER}},
                {"id": "G3", "bus": "b3", "inertia": 4.5 * M_SCALE, "damping": 1.5 * D_SCALE, "reactance": 0.25,
                 "cost_angle": 1.0, "cost_speed": 2.0,
                 "gas": {"node": "gj2", "intake": 0.5, "heat_rate": HEAT_RATE},
                 "water": {"node": "wj2", "intake": 0.3, "power_per_flow": PPF_WATER}},
                {"id": "G4", "bus": "b4", "inertia": 5.5 * M_SCALE, "damping": 2.0 * D_SCALE, "reactance": 0.2,
                 "cost_angle": 0.8, "cost_speed": 1.6,
                 "water": {"node": "wj2", "intake": 0.3, "power_per_flow": PPF_WATER}},
            ],
            "lines": [
                {"from": "b1", "to": "b2", "susceptance": 10.0},
                {"from": "b3", "to": "b4", "susceptance": 10.0},
                {"from": "b2", "to": "b3", "susceptance": 4.0},
                {"from": "b4", "to": "b1", "susceptance": 3.0},
            ],
            "grid_ties": [{"bus": "b2", "susceptance": 5.0}, {"bus": "b4", "susceptance": 5.0}],
        },
        "gas": {
            "nodes": [
                {"id": "gw1", "kind": "source", "head": 70.0, "subsystem": "NG1"},
                {"id": "gs1", "kind": "storage", "head": 60.0, "capacity": R_GAS, "subsystem": "NG1"},
                {"id": "gj1", "kind": "junction", "demand": d_gj1, "subsystem": "NG1"},
                {"id": "gw2", "kind": "source", "head": 60.0, "subsystem": "NG2"},
                {"id": "gs2", "kind": "storage", "head": 50.0, "capacity": R_GAS, "subsystem": "NG2"},
                {"id": "gj2", "kind": "junction", "demand": d_gj2, "subsystem": "NG2"},
            ],
            "pipes": [
                {"from": "gw1", "to": "gs1", "coefficient": 0.05},
                {"from": "gs1", "to": "gj1", "coefficient": c_s1},
                {"from": "gw2", "to": "gs2", "coefficient": 0.05},
                {"from": "gs2", "to": "gj2", "coefficient": c_s2},
            ],
            "compressors": [dict(comp, **{"from": "gj1", "to": "gj2", "bus": "b2"})],
        },
        "water": {
            "nodes": [
                {"id": "wr1", "kind": "reservoir", "head": 40.0, "subsystem": "W1"},
                {"id": "wt1", "kind": "tank", "head": 36.0, "capacity": R_WATER, "subsystem": "W1"},
                {"id": "wj1", "kind": "junction", "demand": d_wj1, "subsystem": "W1"},
                {"id": "wr2", "kind": "reservoir", "head": 38.0, "subsystem": "W2"},
                {"id": "wt2", "kind": "tank", "head": 34.0, "capacity": R_WATER, "subsystem": "W2"},
                {"id": "wj2", "kind": "junction", "demand": d_wj2, "subsystem": "W2"},
            ],
            "pipes": [
                {"from": "wr1", "to": "wt1", "coefficient": 1.2},
                {"from": "wt1", "to": "wj1", "coefficient": c_t1},
                {"from": "wr2", "to": "wt2", "coefficient": 1.2},
                {"from": "wt2", "to": "wj2", "coefficient": c_t2},
                {"from": "wj1", "to": "wj2", "coefficient": 0.3},
            ],
            "treatment_plants": [
                {"id": "tp1", "node": "wj1", "intake": 0.4, "bus": "b3", "power_per_flow": 0.7},
                {"id": "tp2", "node": "wj2", "intake": 0.4, "bus": "b1", "power_per_flow": 0.7},
            ],
        },
        "nominal_cost": 100.0,
    }
}

json.dump(city, sys.stdout, indent=2)
sys.stdout.write("\n")
