"""`ros2 param` against esc-node in the rmw_zenoh flavour: the rcl_interfaces parameter
services answered as rmw_zenoh answers them (a query on the service key with the request's
CDR and the 33-byte attachment; the reply with the same sequence number and client GID),
their service-server graph tokens, and /parameter_events. Requests and responses are encoded
and decoded by rosbags from the .srv definitions; the service hashes are the ones rmw_zenoh
announces for Jazzy's rcl_interfaces."""

import json
import struct
import time

import numpy as np
import pytest
import zenoh
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

from test_security import RMW_NODE as NODE
from zenoh_helpers import binary, free_port, net_flags, wait_for, zenoh_peer_config

TS = get_typestore(Stores.ROS2_JAZZY)
SERVICES = {
    # leaf: (type, Jazzy hash as rmw_zenoh announces it, request, response)
    "get_parameters": ("GetParameters", "bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc",
                       "string[] names", "rcl_interfaces/msg/ParameterValue[] values"),
    "get_parameter_types": ("GetParameterTypes", "da199c878688b3e530bdfe3ca8f74cb9fa0c303101e980a9e8f260e25e1c80ca",
                            "string[] names", "uint8[] types"),
    "set_parameters": ("SetParameters", "56eed9a67e169f9cb6c1f987bc88f868c14a8fc9f743a263bc734c154015d7e0",
                       "rcl_interfaces/msg/Parameter[] parameters", "rcl_interfaces/msg/SetParametersResult[] results"),
    "list_parameters": ("ListParameters", "3e6062bfbb27bfb8730d4cef2558221f51a11646d78e7bb30a1e83afac3aad9d",
                        "string[] prefixes\nuint64 depth", "rcl_interfaces/msg/ListParametersResult result"),
    "describe_parameters": ("DescribeParameters", "845b484d71eb0673dae682f2e3ba3c4851a65a3dcfb97bddd82c5b57e91e4cff",
                            "string[] names", "rcl_interfaces/msg/ParameterDescriptor[] descriptors"),
    "set_parameters_atomically": ("SetParametersAtomically",
                                  "0e192ef259c07fc3c07a13191d27002222e65e00ccec653ca05e856f79285fcd",
                                  "rcl_interfaces/msg/Parameter[] parameters",
                                  "rcl_interfaces/msg/SetParametersResult result"),
}
for _type, _hash, _request, _response in SERVICES.values():
    TS.register(get_types_from_msg(_request, f"esc_test/msg/{_type}Request"))
    TS.register(get_types_from_msg(_response, f"esc_test/msg/{_type}Response"))

CLIENT_GID = bytes(range(100, 116))


def service_token_tail(leaf):
    """The end of the graph token of /tb3_0/esc_node's service server `leaf`, as rmw_zenoh writes it."""
    type_name, hash_, _, _ = SERVICES[leaf]
    return (f"/SS/%/%tb3_0/esc_node/%tb3_0%esc_node%{leaf}/rcl_interfaces::srv::dds_::{type_name}_/"
            f"RIHS01_{hash_}/::,1000:,:,:,,")


class Client:
    """An rmw_zenoh service client: numbered requests with its GID in the attachment. Like rclpy's
    AsyncParameterClient (`ros2 param`), it waits until the node serves all six parameter services."""

    def __init__(self, session, timeout=20):
        self.session, self.seq = session, 0
        wait_for(self.services_are_ready, timeout, "the six parameter services of /tb3_0/esc_node")

    def services_are_ready(self):
        tokens = [str(r.ok.key_expr) for r in self.session.liveliness().get("@ros2_lv/0/**", timeout=1.0)]
        return all(any(t.endswith(service_token_tail(leaf)) for t in tokens) for leaf in SERVICES)

    def call(self, leaf, **fields):
        type_name, hash_, _, _ = SERVICES[leaf]
        self.seq += 1
        attachment = struct.pack("<qqB", self.seq, time.time_ns(), 16) + CLIENT_GID
        request = TS.types[f"esc_test/msg/{type_name}Request"](**fields)
        key = f"0/tb3_0/esc_node/{leaf}/rcl_interfaces::srv::dds_::{type_name}_/RIHS01_{hash_}"
        payload = bytes(TS.serialize_cdr(request, f"esc_test/msg/{type_name}Request"))
        replies = list(self.session.get(key, payload=payload, attachment=attachment, timeout=3.0))
        assert len(replies) == 1 and replies[0].ok is not None, [r.err for r in replies]
        reply = replies[0].ok
        seq, _, length = struct.unpack_from("<qqB", bytes(reply.attachment.to_bytes()))
        assert (seq, length, bytes(reply.attachment.to_bytes())[17:]) == (self.seq, 16, CLIENT_GID)
        assert str(reply.key_expr) == key
        return TS.deserialize_cdr(bytes(reply.payload.to_bytes()), f"esc_test/msg/{type_name}Response")


def value(kind, **v):
    return TS.types["rcl_interfaces/msg/ParameterValue"](
        type=kind, bool_value=v.get("b", False), integer_value=v.get("i", 0), double_value=v.get("d", 0.0),
        string_value=v.get("s", ""), byte_array_value=np.array([], np.uint8), bool_array_value=np.array([], bool),
        integer_array_value=np.array([], np.int64), double_array_value=np.array([], np.float64), string_array_value=[])


def parameter(name, val):
    return TS.types["rcl_interfaces/msg/Parameter"](name=name, value=val)


@pytest.fixture
def node(tmp_path, processes):
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    session = zenoh.open(zenoh_peer_config(listen=[endpoint]))
    (tmp_path / "node.toml").write_text(NODE)
    proc = processes([binary("esc-node"), "--config", str(tmp_path / "node.toml"), *net_flags(connect=[endpoint])])
    Client(session)  # waits, as `ros2 param` does, for all six services
    yield session, proc
    session.close()


def test_the_parameter_services_and_events_are_in_the_ros_graph(node):
    session, _ = node
    tokens = [str(r.ok.key_expr) for r in session.liveliness().get("@ros2_lv/0/**", timeout=2.0)]
    servers = [t for t in tokens if "/SS/" in t]
    assert len(servers) == 6, servers
    for leaf in SERVICES:
        assert sum(t.endswith(service_token_tail(leaf)) for t in servers) == 1, (leaf, servers)
    events = TS.hash_rihs01("rcl_interfaces/msg/ParameterEvent")
    assert any(t.endswith(f"/MP/%/%tb3_0/esc_node/%parameter_events/rcl_interfaces::msg::dds_::ParameterEvent_/"
                          f"{events}/::,10:,:,:,,") for t in tokens), tokens


def test_list_get_types_and_describe_answer_like_rclcpp(node):
    client = Client(node[0])
    listed = client.call("list_parameters", prefixes=[], depth=0).result
    assert {"law.a", "law.c", "law.epsilon", "law.omega", "law.order", "control.rate_hz"} <= set(listed.names)
    assert set(listed.prefixes) == {"law", "filter", "control"}
    assert set(client.call("list_parameters", prefixes=["filter"], depth=0).result.names) == {"filter.enabled", "filter.e"}
    table2 = json.loads(next(iter(node[0].get("tb3_0/esc/params", timeout=2.0))).ok.payload.to_string())
    values = client.call("get_parameters", names=["law.c", "law.order", "law.kappa", "filter.enabled", "nope"]).values
    assert [v.type for v in values] == [3, 4, 2, 1, 0]
    assert values[0].double_value == table2["law.c"] and values[1].string_value == table2["law.order"]
    assert values[2].integer_value == table2["law.kappa"] and values[3].bool_value == table2["filter.enabled"]
    assert list(client.call("get_parameter_types", names=["law.a", "law.order", "nope"]).types) == [3, 4, 0]
    c, epsilon = client.call("describe_parameters", names=["law.c", "law.epsilon"]).descriptors
    assert (c.name, c.type, c.read_only) == ("law.c", 3, False)
    [bounds] = c.floating_point_range
    assert (bounds.from_value, bounds.to_value) == pytest.approx((table2["law.c"] / 10, table2["law.c"] * 10))
    assert (epsilon.read_only, list(epsilon.floating_point_range)) == (True, [])


def test_set_changes_a_gain_publishes_the_event_and_refuses_the_rest_with_a_reason(node):
    session, _ = node
    events = []
    key = f"0/parameter_events/rcl_interfaces::msg::dds_::ParameterEvent_/{TS.hash_rihs01('rcl_interfaces/msg/ParameterEvent')}"
    session.declare_subscriber(key, lambda s: events.append(
        (TS.deserialize_cdr(bytes(s.payload.to_bytes()), "rcl_interfaces/msg/ParameterEvent"), bytes(s.attachment.to_bytes()))))
    time.sleep(0.5)
    client = Client(session)
    results = client.call("set_parameters", parameters=[
        parameter("law.c", value(3, d=25.0)),
        parameter("law.epsilon", value(3, d=0.1)),
        parameter("law.c", value(3, d=1e308)),
        parameter("law.a", value(4, s="big")),
    ]).results
    assert [r.successful for r in results] == [True, False, False, False]
    assert "read-only" in results[1].reason and "law.epsilon" in results[1].reason
    assert "safe range" in results[2].reason and "law.c" in results[2].reason
    assert "a double is expected" in results[3].reason
    [got] = client.call("get_parameters", names=["law.c"]).values
    assert got.double_value == 25.0
    table = json.loads(next(iter(session.get("tb3_0/esc/params", timeout=2.0))).ok.payload.to_string())
    assert table["law.c"] == 25.0, "the node's own params see the same change"
    wait_for(lambda: events, 5, "a parameter event")
    [(event, attachment)] = events
    assert event.node == "/tb3_0/esc_node" and len(attachment) == 33
    assert [(p.name, p.value.type, p.value.double_value) for p in event.changed_parameters] == [("law.c", 3, 25.0)]
    assert event.new_parameters == [] and event.deleted_parameters == []
    assert abs(event.stamp.sec + event.stamp.nanosec * 1e-9 - time.time()) < 5


def test_a_request_without_the_rmw_attachment_or_with_bad_cdr_is_refused(node):
    session, _ = node
    type_name, hash_, _, _ = SERVICES["get_parameters"]
    key = f"0/tb3_0/esc_node/get_parameters/rcl_interfaces::srv::dds_::{type_name}_/RIHS01_{hash_}"
    [reply] = list(session.get(key, payload=b"\x00\x01\x00\x00\x00\x00\x00\x00", timeout=2.0))
    assert reply.ok is None and "attachment" in reply.err.payload.to_string()
    attachment = struct.pack("<qqB", 1, time.time_ns(), 16) + CLIENT_GID
    [reply] = list(session.get(key, payload=b"\x00\x01\x00\x00\xff\xff\xff\x7f", attachment=attachment, timeout=2.0))
    assert reply.ok is None and "names" in reply.err.payload.to_string()


def events_of(session):
    """The /parameter_events samples from now on, decoded by rosbags."""
    events = []
    key = f"0/parameter_events/rcl_interfaces::msg::dds_::ParameterEvent_/{TS.hash_rihs01('rcl_interfaces/msg/ParameterEvent')}"
    subscriber = session.declare_subscriber(key, lambda s: events.append(
        TS.deserialize_cdr(bytes(s.payload.to_bytes()), "rcl_interfaces/msg/ParameterEvent")))
    time.sleep(0.5)
    return events, subscriber


def configured(session):
    return json.loads(next(iter(session.get("tb3_0/esc/params", timeout=2.0))).ok.payload.to_string())


def test_an_atomic_set_with_one_value_out_of_range_changes_nothing_and_says_why(node):
    session, _ = node
    before = configured(session)
    events, _subscriber = events_of(session)
    client = Client(session)
    for bad, why in [(parameter("law.a", value(3, d=before["law.a"] * 100)), "safe range"),
                     (parameter("law.epsilon", value(3, d=0.1)), "read-only"),
                     (parameter("nope", value(3, d=1.0)), "no such parameter")]:
        result = client.call("set_parameters_atomically", parameters=[
            parameter("law.c", value(3, d=before["law.c"] * 2)), bad]).result
        assert not result.successful, bad.name
        assert why in result.reason and f"`{bad.name}`" in result.reason and "none of the 2" in result.reason, result.reason
    got = client.call("get_parameters", names=["law.c", "law.a"]).values
    assert [v.double_value for v in got] == [before["law.c"], before["law.a"]]
    assert configured(session) == before
    time.sleep(0.5)
    assert events == [], "a refused atomic set publishes no change"


def test_an_atomic_set_applies_every_value_and_publishes_one_event(node):
    session, _ = node
    before = configured(session)
    events, _subscriber = events_of(session)
    client = Client(session)
    c, a = before["law.c"] * 2, before["law.a"] / 2
    result = client.call("set_parameters_atomically", parameters=[
        parameter("law.c", value(3, d=c)), parameter("law.a", value(3, d=a))]).result
    assert (result.successful, result.reason) == (True, "")
    assert [v.double_value for v in client.call("get_parameters", names=["law.c", "law.a"]).values] == [c, a]
    after = configured(session)
    assert (after["law.c"], after["law.a"]) == (c, a)
    wait_for(lambda: events, 5, "a parameter event")
    [event] = events
    assert [(p.name, p.value.double_value) for p in event.changed_parameters] == [("law.c", c), ("law.a", a)]
