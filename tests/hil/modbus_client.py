#!/usr/bin/python3
"""A SCADA's view of leakd through python3-pymodbus (docs/scada.md): reads the register map or
writes one coil, and prints what it got as one JSON line. Used by tests/hil/test_modbus_clients.cpp.

  modbus_client.py --port P [--source ADDR] read
  modbus_client.py --port P [--source ADDR] coil ADDRESS 0|1

Exit 0 when the request was answered (an exception is an answer: {"exception": code}), 2 when
pymodbus is missing, 1 when the server did not answer.
"""
import argparse
import json
import math
import struct
import sys

try:
    from pymodbus.client import ModbusTcpClient
except ImportError as e:  # the test skips with this message
    print(f"pymodbus is not installed ({e}); scripts/setup installs python3-pymodbus")
    sys.exit(2)

# The register map of docs/scada.md (src/daemon/include/leakd/daemon/modbus_register_map.hpp).
STATES = ["STARTING", "MONITORING", "LEAK", "ISOLATED", "FAULT"]
FLAGS = ["alarm", "acknowledged", "fault", "stale", "outputs_safe", "isolated", "daq_parked",
         "position_outside"]
QUANTITIES = ["position_m", "position_real_m", "position_ci95_m", "leak_flow_m3s", "q_in_m3s",
              "q_out_m3s", "h_in_m", "h_out_m", "t_in_c", "t_out_c", "friction", "phi",
              "threshold"]


def as_float(hi, lo):
    v = struct.unpack(">f", struct.pack(">HH", hi, lo))[0]
    return None if math.isnan(v) else v


def read(client, unit):
    r = client.read_input_registers(0, 112, slave=unit)
    if r.isError():
        return {"exception": getattr(r, "exception_code", None)}
    reg = r.registers
    out = {
        "state": STATES[reg[0]] if reg[0] < len(STATES) else reg[0],
        "flags": {name: bool(reg[1] >> i & 1) for i, name in enumerate(FLAGS)},
        "heartbeat": reg[2],
        "plant_time_s": ((reg[6] << 16) | reg[7]) / 10.0,
        "valve_count": reg[5],
    }
    for i, name in enumerate(QUANTITIES):
        a = 16 + 4 * i
        scaled = reg[a + 2] - 65536 if reg[a + 2] >= 32768 else reg[a + 2]
        out[name] = {"float": as_float(reg[a], reg[a + 1]), "scaled": scaled, "quality": reg[a + 3]}
    out["valves_open_percent"] = [as_float(reg[80 + 4 * i], reg[81 + 4 * i]) for i in range(reg[5])]
    bits = client.read_discrete_inputs(0, 8, slave=unit)
    out["discrete"] = {name: bool(bits.bits[i]) for i, name in enumerate(FLAGS)}
    return out


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--unit", type=int, default=1)
    p.add_argument("--source", help="the client's own address (an allow-list test)")
    sub = p.add_subparsers(dest="what", required=True)
    sub.add_parser("read")
    c = sub.add_parser("coil")
    c.add_argument("address", type=int)
    c.add_argument("value", type=int, choices=[0, 1])
    a = p.parse_args()

    kwargs = {"port": a.port, "timeout": 5}
    if a.source:
        kwargs["source_address"] = (a.source, 0)
    client = ModbusTcpClient(a.host, **kwargs)
    if not client.connect():
        print(json.dumps({"error": "no connection"}))
        return 1
    try:
        if a.what == "read":
            out = read(client, a.unit)
        else:
            r = client.write_coil(a.address, bool(a.value), slave=a.unit)
            out = ({"exception": r.exception_code} if r.isError() and hasattr(r, "exception_code")
                   else {"error": str(r)} if r.isError() else {"ok": True, "reply": str(r)})
    finally:
        client.close()
    print(json.dumps(out))
    return 1 if "error" in out else 0


if __name__ == "__main__":
    sys.exit(main())
