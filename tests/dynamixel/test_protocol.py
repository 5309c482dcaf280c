"""Protocol layer: every reference vector byte for byte, stuffing, fast status, bad input."""

from __future__ import annotations

import pytest

from planar2t.dynamixel import protocol as p
from planar2t.dynamixel.errors import CRCError, DynamixelError
from planar2t.dynamixel.stream import StreamParser


def u32(v: int) -> bytes:
    return v.to_bytes(4, "little", signed=True)


def test_crc_check_value_is_0xfee8() -> None:
    # The catalogue check value of CRC-16/UMTS (dynamixel-vectors.json "crc_check_123456789").
    assert p.crc16(b"123456789") == 0xFEE8


def test_running_crc_equals_crc_of_concatenation() -> None:
    assert p.crc16(b"6789", p.crc16(b"12345")) == p.crc16(b"123456789")


BUILT = {
    "ping_id1": lambda: p.ping(1),
    "ping_broadcast": lambda: p.ping(p.BROADCAST_ID),
    "read_present_position_id1": lambda: p.read(1, 132, 4),
    "write_goal_position_512_id1": lambda: p.write(1, 116, u32(512)),
    "write_goal_position_20480_id1": lambda: p.write(1, 116, u32(20480)),
    "torque_enable_on_id1": lambda: p.write(1, 64, b"\x01"),
    "torque_enable_off_id1": lambda: p.write(1, 64, b"\x00"),
    "operating_mode_extended_id1": lambda: p.write(1, 11, b"\x04"),
    "profile_velocity_100_id2": lambda: p.write(2, 112, u32(100)),
    "sync_write_goal_position_1_2": lambda: p.sync_write(116, 4, {1: u32(150), 2: u32(170)}),
    "sync_read_present_position_1_2": lambda: p.sync_read([1, 2], 132, 4),
    "sync_read_vel_pos_1_2": lambda: p.sync_read([1, 2], 128, 8),
    "reboot_id1": lambda: p.reboot(1),
    "factory_reset_except_id": lambda: p.factory_reset(1, 0x01),
    "reg_write_goal_velocity_200": lambda: p.reg_write(1, 104, u32(200)),
    "action_id1": lambda: p.action(1),
    "fast_sync_read_3_7_4": lambda: p.fast_sync_read([3, 7, 4], 132, 4),
    "backup_store_id1": lambda: p.build_instruction(1, p.Instruction.CONTROL_TABLE_BACKUP,
                                                    b"\x01CTRL"),
    "ping_id1_status_mx64": lambda: p.build_status(1, 0, bytes([0x37, 0x01, 0x2A])),
    "ping_id1_status_xm430_emanual": lambda: p.build_status(1, 0, bytes([0x06, 0x04, 0x26])),
    "status_present_position_166": lambda: p.build_status(1, 0, u32(166)),
    "status_ok_id1": lambda: p.build_status(1),
    "sync_read_status_id2_2079": lambda: p.build_status(2, 0, u32(2079)),
    "status_error_access": lambda: p.build_status(1, 7),
    "status_error_crc": lambda: p.build_status(1, 3),
}


def test_every_vector_has_a_builder(vectors: dict[str, bytes]) -> None:
    assert set(BUILT) == set(vectors)


@pytest.mark.parametrize("name", sorted(BUILT))
def test_vector_built_byte_for_byte(name: str, vectors: dict[str, bytes]) -> None:
    assert BUILT[name]().hex(" ") == vectors[name].hex(" ")


@pytest.mark.parametrize("name", sorted(BUILT))
def test_vector_parsed_and_rebuilt(name: str, vectors: dict[str, bytes]) -> None:
    pkt = p.parse_packet(vectors[name])
    rebuilt = p.build_instruction(pkt.servo_id, pkt.instruction, pkt.params)
    assert rebuilt == vectors[name]


def test_status_vectors_decode_values(vectors: dict[str, bytes]) -> None:
    st = p.parse_status(vectors["status_present_position_166"])
    assert (st.servo_id, st.error, st.alert, int.from_bytes(st.params, "little")) == (1, 0, False,
                                                                                     166)
    ping = p.parse_status(vectors["ping_id1_status_mx64"])
    assert ping.params[0] | ping.params[1] << 8 == 311
    assert p.parse_status(vectors["status_error_access"]).error == 7
    assert p.parse_status(vectors["status_error_crc"]).error == 3
    assert int.from_bytes(p.parse_status(vectors["sync_read_status_id2_2079"]).params,
                          "little") == 2079


def test_alert_bit_is_decoded_separately_from_error_number() -> None:
    st = p.parse_status(p.build_status(5, 4, alert=True))
    assert (st.error, st.alert) == (4, True)


def test_status_with_ff_ff_fd_is_stuffed_and_parses_back() -> None:
    # -131073 = 0xFFFDFFFF, bytes FF FF FD FF: a legal extended-mode position (§1 of the facts).
    frame = p.build_status(1, 0, u32(-131073))
    assert b"\xff\xff\xfd\xfd" in frame[7:]
    assert frame[5] | frame[6] << 8 == 9  # LENGTH counts the inserted byte
    st = p.parse_status(frame)
    assert int.from_bytes(st.params, "little", signed=True) == -131073


def test_goal_position_write_with_ff_ff_fd_is_stuffed_on_the_wire() -> None:
    # The instruction side of byte stuffing, byte by byte (§1: stuff, rewrite LENGTH, CRC over
    # the stuffed bytes): Write of Goal Position (116) = -131073 to ID 1.
    expected_head = (b"\xff\xff\xfd\x00\x01" + (10).to_bytes(2, "little")  # 3 + 6 + 1 stuffed
                     + b"\x03\x74\x00" + b"\xff\xff\xfd\xfd\xff")
    frame = p.write(1, 116, u32(-131073))
    assert frame == expected_head + p.crc16(expected_head).to_bytes(2, "little")
    assert p.parse_packet(frame).params == b"\x74\x00" + u32(-131073)


def test_unstuffed_packet_as_sent_by_the_official_sdk_is_accepted() -> None:
    # The SDK computes LENGTH and CRC over the unstuffed bytes (its addStuffing result is lost).
    body = bytes([p.Instruction.WRITE]) + (116).to_bytes(2, "little") + u32(-131073)
    head = p.HEADER + bytes([1, len(body) + 2, 0]) + body
    frame = head + p.crc16(head).to_bytes(2, "little")
    pkt = p.parse_packet(frame)
    assert pkt.params[2:] == u32(-131073)
    assert StreamParser().feed(frame)[0].params == pkt.params


def test_fast_sync_read_status_running_crcs_match_the_emanual() -> None:
    # e-manual example: IDs 3, 7, 4 with inner CRCs 0x0884, 0xCA16 and 0x9ED1 (facts sheet §2).
    blocks = [(3, 0, u32(166)), (7, 0, u32(2079)), (4, 0, u32(1023))]
    frame = p.build_fast_status(blocks)
    crcs = [int.from_bytes(frame[k:k + 2], "little") for k in (14, 22, 30)]
    assert crcs == [0x0884, 0xCA16, 0x9ED1]
    statuses = p.parse_fast_status(p.parse_packet(frame), {3: 4, 7: 4, 4: 4})
    assert {i: int.from_bytes(s.params, "little") for i, s in statuses.items()} == {
        3: 166, 7: 2079, 4: 1023}


def test_fast_status_inner_crc_error_is_detected() -> None:
    frame = bytearray(p.build_fast_status([(1, 0, u32(1)), (2, 0, u32(2))]))
    frame[14] ^= 0xFF  # first inner CRC; the outer CRC is recomputed so only the inner fails
    frame[-2:] = p.crc16(frame[:-2]).to_bytes(2, "little")
    with pytest.raises(CRCError):
        p.parse_fast_status(p.parse_packet(bytes(frame)), {1: 4, 2: 4})


def test_bulk_packets_layout() -> None:
    pkt = p.parse_packet(p.bulk_read([(1, 132, 4), (2, 64, 1)]))
    assert pkt.params == bytes([1, 132, 0, 4, 0, 2, 64, 0, 1, 0])
    assert len(p.bulk_read([(1, 132, 4), (2, 64, 1)])) == 7 + 3 + 5 * 2
    pkt = p.parse_packet(p.bulk_write([(1, 116, u32(5)), (2, 64, b"\x01")]))
    assert pkt.params == bytes([1, 116, 0, 4, 0, 5, 0, 0, 0, 2, 64, 0, 1, 0, 1])
    assert p.parse_packet(p.clear(1)).params == p.CLEAR_MULTI_TURN


def test_parse_rejects_bad_crc_and_short_frames(vectors: dict[str, bytes]) -> None:
    bad = bytearray(vectors["status_ok_id1"])
    bad[-1] ^= 1
    with pytest.raises(CRCError):
        p.parse_packet(bytes(bad))
    with pytest.raises(DynamixelError):
        p.parse_packet(b"\xff\xff\xfd\x00\x01")
    with pytest.raises(DynamixelError):
        p.parse_status(vectors["ping_id1"])  # an instruction, not a status


@pytest.mark.parametrize("call, word", [
    (lambda: p.read(253, 0, 1), "servo_id"),
    (lambda: p.read(254, 0, 1), "servo_id"),
    (lambda: p.ping(-1), "servo_id"),
    (lambda: p.read(1, 70000, 1), "address"),
    (lambda: p.read(1, 0, 0), "length"),
    (lambda: p.write(1, 0, b""), "data"),
    (lambda: p.sync_read([], 0, 1), "ids"),
    (lambda: p.sync_read([1, 1], 0, 1), "ids"),
    (lambda: p.sync_write(116, 4, {1: b"\x00"}), "length"),
    (lambda: p.factory_reset(1, 3), "option"),
    (lambda: p.write(1, 0, bytes(2000)), "limit"),
    (lambda: p.bulk_read([(1, 0, 1), (1, 2, 1)]), "requests"),
])
def test_bad_arguments_raise_value_error_naming_them(call, word: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=word):
        call()
