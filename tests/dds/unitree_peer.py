#!/usr/bin/env python3
"""A CycloneDDS peer speaking the Unitree SDK2 topics, for Felis' interop tests (issue 32).

It plays either side of the Go2's low-level interface with the CycloneDDS Python binding
(`pip install cyclonedds==11.0.1`), pinned to the loopback interface:

  lowlevel-client  an SDK2 low-level program: waits for rt/lowstate (checks its CRC), then sends
                   rt/lowcmd (sealed with the SDK's CRC) holding the joints at a target, and
                   reports what the robot's joints did, as one JSON line.
  sport-client     the SDK's SportClient: StandUp, Move repeated, StopMove over rt/api/sport,
                   reading rt/sportmodestate, and reports how far the robot walked.
  robot            a stand-in Go2 firmware: publishes rt/lowstate at 500 Hz and
                   rt/wirelesscontroller (and with --sport rt/sportmodestate), counts the rt/lowcmd it receives (CRC-valid or not),
                   and reports them as one JSON line.

The message types are declared here from the SDK's IDL field lists (go2-facts.md §4.2); the CRC is
the SDK's algorithm (go2-facts.md §4.3) over the C layout of the struct.
"""

import argparse
import json
import os
import struct
import sys
import time
from dataclasses import dataclass, field

LO_URI = (
    "<CycloneDDS><Domain><General><Interfaces>"
    '<NetworkInterface name="lo" multicast="true"/>'
    "</Interfaces></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>"
)
os.environ["CYCLONEDDS_URI"] = LO_URI

import cyclonedds.idl as idl  # noqa: E402
import cyclonedds.idl.annotations as annotate  # noqa: E402
import cyclonedds.idl.types as types  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402


@dataclass
@annotate.final
class MotorCmd_(idl.IdlStruct, typename="unitree_go.msg.dds_.MotorCmd_"):
    mode: types.uint8 = 0
    q: types.float32 = 0.0
    dq: types.float32 = 0.0
    tau: types.float32 = 0.0
    kp: types.float32 = 0.0
    kd: types.float32 = 0.0
    reserve: types.array[types.uint32, 3] = field(default_factory=lambda: [0, 0, 0])


@dataclass
@annotate.final
class BmsCmd_(idl.IdlStruct, typename="unitree_go.msg.dds_.BmsCmd_"):
    off: types.uint8 = 0
    reserve: types.array[types.uint8, 3] = field(default_factory=lambda: [0, 0, 0])


@dataclass
@annotate.final
class LowCmd_(idl.IdlStruct, typename="unitree_go.msg.dds_.LowCmd_"):
    head: types.array[types.uint8, 2] = field(default_factory=lambda: [0xFE, 0xEF])
    level_flag: types.uint8 = 0xFF
    frame_reserve: types.uint8 = 0
    sn: types.array[types.uint32, 2] = field(default_factory=lambda: [0, 0])
    version: types.array[types.uint32, 2] = field(default_factory=lambda: [0, 0])
    bandwidth: types.uint16 = 0
    motor_cmd: types.array[MotorCmd_, 20] = field(default_factory=lambda: [MotorCmd_() for _ in range(20)])
    bms_cmd: BmsCmd_ = field(default_factory=BmsCmd_)
    wireless_remote: types.array[types.uint8, 40] = field(default_factory=lambda: [0] * 40)
    led: types.array[types.uint8, 12] = field(default_factory=lambda: [0] * 12)
    fan: types.array[types.uint8, 2] = field(default_factory=lambda: [0, 0])
    gpio: types.uint8 = 0
    reserve: types.uint32 = 0
    crc: types.uint32 = 0


@dataclass
@annotate.final
class IMUState_(idl.IdlStruct, typename="unitree_go.msg.dds_.IMUState_"):
    quaternion: types.array[types.float32, 4] = field(default_factory=lambda: [1.0, 0.0, 0.0, 0.0])
    gyroscope: types.array[types.float32, 3] = field(default_factory=lambda: [0.0] * 3)
    accelerometer: types.array[types.float32, 3] = field(default_factory=lambda: [0.0, 0.0, 9.81])
    rpy: types.array[types.float32, 3] = field(default_factory=lambda: [0.0] * 3)
    temperature: types.uint8 = 0


@dataclass
@annotate.final
class MotorState_(idl.IdlStruct, typename="unitree_go.msg.dds_.MotorState_"):
    mode: types.uint8 = 0
    q: types.float32 = 0.0
    dq: types.float32 = 0.0
    ddq: types.float32 = 0.0
    tau_est: types.float32 = 0.0
    q_raw: types.float32 = 0.0
    dq_raw: types.float32 = 0.0
    ddq_raw: types.float32 = 0.0
    temperature: types.uint8 = 0
    lost: types.uint32 = 0
    reserve: types.array[types.uint32, 2] = field(default_factory=lambda: [0, 0])


@dataclass
@annotate.final
class BmsState_(idl.IdlStruct, typename="unitree_go.msg.dds_.BmsState_"):
    version_high: types.uint8 = 0
    version_low: types.uint8 = 0
    status: types.uint8 = 0
    soc: types.uint8 = 0
    current: types.int32 = 0
    cycle: types.uint16 = 0
    bq_ntc: types.array[types.uint8, 2] = field(default_factory=lambda: [0, 0])
    mcu_ntc: types.array[types.uint8, 2] = field(default_factory=lambda: [0, 0])
    cell_vol: types.array[types.uint16, 15] = field(default_factory=lambda: [0] * 15)


@dataclass
@annotate.final
class LowState_(idl.IdlStruct, typename="unitree_go.msg.dds_.LowState_"):
    head: types.array[types.uint8, 2] = field(default_factory=lambda: [0xFE, 0xEF])
    level_flag: types.uint8 = 0
    frame_reserve: types.uint8 = 0
    sn: types.array[types.uint32, 2] = field(default_factory=lambda: [0, 0])
    version: types.array[types.uint32, 2] = field(default_factory=lambda: [0, 0])
    bandwidth: types.uint16 = 0
    imu_state: IMUState_ = field(default_factory=IMUState_)
    motor_state: types.array[MotorState_, 20] = field(default_factory=lambda: [MotorState_() for _ in range(20)])
    bms_state: BmsState_ = field(default_factory=BmsState_)
    foot_force: types.array[types.int16, 4] = field(default_factory=lambda: [0] * 4)
    foot_force_est: types.array[types.int16, 4] = field(default_factory=lambda: [0] * 4)
    tick: types.uint32 = 0
    wireless_remote: types.array[types.uint8, 40] = field(default_factory=lambda: [0] * 40)
    bit_flag: types.uint8 = 0
    adc_reel: types.float32 = 0.0
    temperature_ntc1: types.uint8 = 0
    temperature_ntc2: types.uint8 = 0
    power_v: types.float32 = 0.0
    power_a: types.float32 = 0.0
    fan_frequency: types.array[types.uint16, 4] = field(default_factory=lambda: [0] * 4)
    reserve: types.uint32 = 0
    crc: types.uint32 = 0


@dataclass
@annotate.final
class WirelessController_(idl.IdlStruct, typename="unitree_go.msg.dds_.WirelessController_"):
    lx: types.float32 = 0.0
    ly: types.float32 = 0.0
    rx: types.float32 = 0.0
    ry: types.float32 = 0.0
    keys: types.uint16 = 0


@dataclass
@annotate.final
class TimeSpec_(idl.IdlStruct, typename="unitree_go.msg.dds_.TimeSpec_"):
    sec: types.int32 = 0
    nanosec: types.uint32 = 0


@dataclass
@annotate.final
class PathPoint_(idl.IdlStruct, typename="unitree_go.msg.dds_.PathPoint_"):
    t_from_start: types.float32 = 0.0
    x: types.float32 = 0.0
    y: types.float32 = 0.0
    yaw: types.float32 = 0.0
    vx: types.float32 = 0.0
    vy: types.float32 = 0.0
    vyaw: types.float32 = 0.0


@dataclass
@annotate.final
class SportModeState_(idl.IdlStruct, typename="unitree_go.msg.dds_.SportModeState_"):
    stamp: TimeSpec_ = field(default_factory=TimeSpec_)
    error_code: types.uint32 = 0
    imu_state: IMUState_ = field(default_factory=IMUState_)
    mode: types.uint8 = 0
    progress: types.float32 = 0.0
    gait_type: types.uint8 = 0
    foot_raise_height: types.float32 = 0.0
    position: types.array[types.float32, 3] = field(default_factory=lambda: [0.0] * 3)
    body_height: types.float32 = 0.0
    velocity: types.array[types.float32, 3] = field(default_factory=lambda: [0.0] * 3)
    yaw_speed: types.float32 = 0.0
    range_obstacle: types.array[types.float32, 4] = field(default_factory=lambda: [0.0] * 4)
    foot_force: types.array[types.int16, 4] = field(default_factory=lambda: [0] * 4)
    foot_position_body: types.array[types.float32, 12] = field(default_factory=lambda: [0.0] * 12)
    foot_speed_body: types.array[types.float32, 12] = field(default_factory=lambda: [0.0] * 12)
    path_point: types.array[PathPoint_, 10] = field(default_factory=lambda: [PathPoint_() for _ in range(10)])


@dataclass
@annotate.final
class RequestIdentity_(idl.IdlStruct, typename="unitree_api.msg.dds_.RequestIdentity_"):
    id: types.int64 = 0
    api_id: types.int64 = 0


@dataclass
@annotate.final
class RequestLease_(idl.IdlStruct, typename="unitree_api.msg.dds_.RequestLease_"):
    id: types.int64 = 0


@dataclass
@annotate.final
class RequestPolicy_(idl.IdlStruct, typename="unitree_api.msg.dds_.RequestPolicy_"):
    priority: types.int32 = 0
    noreply: bool = False


@dataclass
@annotate.final
class RequestHeader_(idl.IdlStruct, typename="unitree_api.msg.dds_.RequestHeader_"):
    identity: RequestIdentity_ = field(default_factory=RequestIdentity_)
    lease: RequestLease_ = field(default_factory=RequestLease_)
    policy: RequestPolicy_ = field(default_factory=RequestPolicy_)


@dataclass
@annotate.final
class Request_(idl.IdlStruct, typename="unitree_api.msg.dds_.Request_"):
    header: RequestHeader_ = field(default_factory=RequestHeader_)
    parameter: str = ""
    binary: types.sequence[types.uint8] = field(default_factory=list)


@dataclass
@annotate.final
class ResponseStatus_(idl.IdlStruct, typename="unitree_api.msg.dds_.ResponseStatus_"):
    code: types.int32 = 0


@dataclass
@annotate.final
class ResponseHeader_(idl.IdlStruct, typename="unitree_api.msg.dds_.ResponseHeader_"):
    identity: RequestIdentity_ = field(default_factory=RequestIdentity_)
    status: ResponseStatus_ = field(default_factory=ResponseStatus_)


@dataclass
@annotate.final
class Response_(idl.IdlStruct, typename="unitree_api.msg.dds_.Response_"):
    header: ResponseHeader_ = field(default_factory=ResponseHeader_)
    data: str = ""
    binary: types.sequence[types.uint8] = field(default_factory=list)


def _crc_table():
    table = []
    for byte in range(256):
        crc = byte << 24
        for _ in range(8):
            crc = ((crc << 1) ^ 0x04C11DB7) if crc & 0x80000000 else (crc << 1)
        table.append(crc & 0xFFFFFFFF)
    return table


_TABLE = _crc_table()


def crc32_words(words):
    """CRC-32, polynomial 0x04C11DB7, init all ones, MSB first on 32-bit words, no final XOR.

    Byte-wise with a table: each word fed most significant byte first is the same bit stream as
    the SDK's word-wise loop."""
    crc = 0xFFFFFFFF
    for b in struct.pack(">%dI" % len(words), *words):
        crc = ((crc << 8) & 0xFFFFFFFF) ^ _TABLE[(crc >> 24) ^ b]
    return crc


def crc_of(packed):
    n = len(packed) // 4 - 1
    return crc32_words(struct.unpack("<%dI" % n, packed[: 4 * n]))


def pack_low_cmd(c):
    out = struct.pack("<2BBB2I2IH2x", *c.head, c.level_flag, c.frame_reserve, *c.sn, *c.version, c.bandwidth)
    for m in c.motor_cmd:
        out += struct.pack("<B3x5f3I", m.mode, m.q, m.dq, m.tau, m.kp, m.kd, *m.reserve)
    out += struct.pack("<4B", c.bms_cmd.off, *c.bms_cmd.reserve)
    out += struct.pack("<40B12B2BBx2I", *c.wireless_remote, *c.led, *c.fan, c.gpio, c.reserve, c.crc)
    assert len(out) == 812
    return out


def pack_low_state(s):
    out = struct.pack("<2BBB2I2IH2x", *s.head, s.level_flag, s.frame_reserve, *s.sn, *s.version, s.bandwidth)
    i = s.imu_state
    out += struct.pack("<13fB3x", *i.quaternion, *i.gyroscope, *i.accelerometer, *i.rpy, i.temperature)
    for m in s.motor_state:
        out += struct.pack("<B3x7fB3x3I", m.mode, m.q, m.dq, m.ddq, m.tau_est, m.q_raw, m.dq_raw, m.ddq_raw, m.temperature, m.lost, *m.reserve)
    b = s.bms_state
    out += struct.pack("<4BiH4B15H", b.version_high, b.version_low, b.status, b.soc, b.current, b.cycle, *b.bq_ntc, *b.mcu_ntc, *b.cell_vol)
    out += struct.pack("<8hI", *s.foot_force, *s.foot_force_est, s.tick)
    out += struct.pack("<41B3xf2B2x2f4H2I", *s.wireless_remote, s.bit_flag, s.adc_reel, s.temperature_ntc1, s.temperature_ntc2, s.power_v, s.power_a, *s.fan_frequency, s.reserve, s.crc)
    assert len(out) == 1180, len(out)
    return out


def lowlevel_client(dp, args):
    """Hold joint `args.joint` at `args.target` with kp/kd; report the joint's travel."""
    state_reader = DataReader(dp, Topic(dp, "rt/lowstate", LowState_))
    cmd_writer = DataWriter(dp, Topic(dp, "rt/lowcmd", LowCmd_))
    deadline = time.time() + args.timeout
    first, last, states, bad_crc = None, None, 0, 0
    sent = 0
    while time.time() < deadline:
        for s in state_reader.take(N=64):
            if not isinstance(s, LowState_):
                continue  # a writer's disposal, not a sample
            if crc_of(pack_low_state(s)) != s.crc:
                bad_crc += 1
                continue
            states += 1
            last = s
            if first is None:
                first = s
                start = time.time()
        if first is not None:
            cmd = LowCmd_()
            for j in range(20):
                m = cmd.motor_cmd[j]
                if j < 12:
                    m.mode = 0x01
                    m.q = last.motor_state[j].q if j != args.joint else args.target
                    m.kp, m.kd = args.kp, args.kd
                else:
                    m.q, m.dq = 2.146e9, 16000.0
            if args.corrupt:
                cmd.crc = 0xDEADBEEF
            else:
                cmd.crc = crc_of(pack_low_cmd(cmd))
            cmd_writer.write(cmd)
            sent += 1
            if time.time() - start > args.hold:
                break
        time.sleep(0.005)
    out = {
        "states": states,
        "bad_crc": bad_crc,
        "sent": sent,
        "q_first": first.motor_state[args.joint].q if first else None,
        "q_last": last.motor_state[args.joint].q if last else None,
        "tick_first": first.tick if first else None,
        "tick_last": last.tick if last else None,
    }
    print(json.dumps(out), flush=True)


def sport_client(dp, args):
    """The SDK's SportClient: StandUp, then Move(vx) repeated, StopMove; report the walk."""
    req_w = DataWriter(dp, Topic(dp, "rt/api/sport/request", Request_))
    resp_r = DataReader(dp, Topic(dp, "rt/api/sport/response", Response_))
    state_r = DataReader(dp, Topic(dp, "rt/sportmodestate", SportModeState_))
    deadline = time.time() + args.timeout
    first = last = None
    codes = {}
    seq = 0

    def call(api_id, parameter=""):
        nonlocal seq
        seq += 1
        req_w.write(Request_(header=RequestHeader_(identity=RequestIdentity_(id=seq, api_id=api_id)), parameter=parameter))

    def pump():
        nonlocal first, last
        for r in resp_r.take(N=64):
            if isinstance(r, Response_):
                codes[str(r.header.identity.api_id)] = r.header.status.code
        for st in state_r.take(N=64):
            if isinstance(st, SportModeState_):
                last = st
                if first is None:
                    first = st

    while first is None and time.time() < deadline:
        pump()
        time.sleep(0.01)
    for _ in range(40):  # StandUp until answered (the service's reader may still be discovering us)
        call(1004)
        time.sleep(0.1)
        pump()
        if "1004" in codes:
            break
    time.sleep(2.0)
    pump()
    stood = last.body_height if last else None
    start = list(last.position) if last else None
    t0 = time.time()
    while time.time() - t0 < args.hold and time.time() < deadline:
        call(1008, json.dumps({"x": args.vx, "y": 0.0, "z": 0.0}))
        time.sleep(0.05)
        pump()
    call(1003)
    time.sleep(0.3)
    pump()
    end = list(last.position) if last else None
    walked = ((end[0] - start[0]) ** 2 + (end[1] - start[1]) ** 2) ** 0.5 if start and end else None
    print(json.dumps({"codes": codes, "stood_height": stood, "walked_m": walked, "mode": last.mode if last else None}), flush=True)


def robot(dp, args):
    """Publish rt/lowstate at 500 Hz (and the wireless controller's keys), count rt/lowcmd."""
    state_writer = DataWriter(dp, Topic(dp, "rt/lowstate", LowState_))
    wireless_writer = DataWriter(dp, Topic(dp, "rt/wirelesscontroller", WirelessController_))
    cmd_reader = DataReader(dp, Topic(dp, "rt/lowcmd", LowCmd_))
    sport_writer = DataWriter(dp, Topic(dp, "rt/sportmodestate", SportModeState_)) if args.sport else None
    t0 = time.time()
    tick, good, bad, first_cmd = 0, 0, 0, None
    last_kp = None
    while time.time() - t0 < args.seconds:
        s = LowState_(tick=2 * tick)  # the firmware's millisecond counter
        for j in range(12):
            s.motor_state[j].q = 0.1 * j
        s.foot_force = [30, 31, 32, 33]
        s.crc = 0xBAD if (args.bad_crc_every and tick % args.bad_crc_every == 0) else crc_of(pack_low_state(s))
        state_writer.write(s)
        if tick % 10 == 0:
            wireless_writer.write(WirelessController_(ly=args.stick_ly, keys=args.keys))
            if sport_writer is not None:
                sport_writer.write(SportModeState_(mode=1, body_height=0.3))
        for c in cmd_reader.take(N=64):
            if not isinstance(c, LowCmd_):
                continue  # a writer's disposal, not a sample
            if c.crc == crc_of(pack_low_cmd(c)) and list(c.head) == [0xFE, 0xEF]:
                good += 1
                last_kp = c.motor_cmd[0].kp
                if first_cmd is None:
                    first_cmd = tick
            else:
                bad += 1
        tick += 1
        time.sleep(max(0.0, t0 + tick * 0.002 - time.time()))
    print(json.dumps({"ticks": tick, "lowcmd_good": good, "lowcmd_bad": bad, "first_cmd_tick": first_cmd, "last_kp": last_kp}), flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["lowlevel-client", "robot", "sport-client"])
    ap.add_argument("--vx", type=float, default=0.4)
    ap.add_argument("--domain", type=int, default=7)
    ap.add_argument("--timeout", type=float, default=20.0)
    ap.add_argument("--hold", type=float, default=2.0)
    ap.add_argument("--joint", type=int, default=1)
    ap.add_argument("--target", type=float, default=0.5)
    ap.add_argument("--kp", type=float, default=40.0)
    ap.add_argument("--kd", type=float, default=1.0)
    ap.add_argument("--corrupt", action="store_true")
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--bad-crc-every", type=int, default=0)
    ap.add_argument("--keys", type=int, default=0)
    ap.add_argument("--stick-ly", type=float, default=0.0)
    ap.add_argument("--sport", action="store_true", help="also publish rt/sportmodestate (sport mode on)")
    args = ap.parse_args()
    dp = DomainParticipant(args.domain)
    {"lowlevel-client": lowlevel_client, "robot": robot, "sport-client": sport_client}[args.mode](dp, args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
