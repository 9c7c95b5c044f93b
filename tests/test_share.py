"""review_app.share and ``review-app export`` / ``clip``: what other viewers and people receive.

The exports are read back the way their users read them: the MCAP with the standard
``mcap`` reader, ROS 2 messages with ``mcap_ros2``'s decoder and the Foxglove messages
with the official schemas (and with the schema the file carries); the .rrd with
``rerun-sdk``'s reader; the clip's frames and length with imageio-ffmpeg's ffmpeg and its
subtitles with the ``srt`` parser.
"""

from __future__ import annotations

import datetime as dt
import subprocess
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pyarrow as pa
import pytest
import srt
from foxglove_schemas_protobuf.Event_pb2 import Event
from foxglove_schemas_protobuf.Log_pb2 import Log
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rerun.chunk import RrdReader

from review_app.cli import main
from review_app.cli.commands.clip import clip_time
from review_app.errors import QueryError
from review_app.narrate import MIN_CUE_S, Levels
from review_app.paths import data_dir
from review_app.share import (
    ClipSettings,
    EpisodeMotion,
    ReplayRenderer,
    clip_camera,
    clip_cues,
    episode_segments,
    frame_times,
    load_share_inputs,
    render_clip,
    rerun_entities,
    robot_geometry,
)

LEVELS = Levels(3, 2, 2)
#: The bundled demo episode (the paper's pick-and-place, 33.4 s).
DEMO = data_dir("scenes") / "demo" / "pick_and_place.mcap"


@pytest.fixture(scope="module")
def demo():  # type: ignore[no-untyped-def]
    """The bundled demo episode, its robot and kitchen, ingested into a scratch memory."""
    inputs = load_share_inputs(DEMO)
    yield inputs
    inputs.memory.close()


@pytest.fixture(scope="module")
def segments(demo):  # type: ignore[no-untyped-def]
    return episode_segments(demo.memory, demo.episode_id, LEVELS)


# ------------------------------------------------------------------ Foxglove MCAP


@pytest.fixture(scope="module")
def mcap_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("export") / "demo.mcap"
    assert main(["export", str(DEMO), "--levels", "3", "2", "2", "--out", str(out)]) == 0
    return out


def _read_mcap(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time ns, decoded message)], decoding ROS 2 CDR and Foxglove protobuf."""
    official = {"foxglove.Log": Log, "foxglove.Event": Event, "foxglove.SceneUpdate": SceneUpdate}
    ros2 = DecoderFactory()
    decoders: dict[int, object] = {}
    out: dict[str, list[tuple[int, object]]] = {}
    with path.open("rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            assert schema is not None
            if schema.id not in decoders:
                if schema.encoding == "protobuf":
                    # the file is self-describing: its descriptor set builds the same message type
                    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
                    pool = descriptor_pool.DescriptorPool()
                    for fd in fds.file:
                        pool.Add(fd)
                    from_file = message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))
                    official_type = official[schema.name]
                    assert [f.name for f in from_file.DESCRIPTOR.fields] == [
                        f.name for f in official_type.DESCRIPTOR.fields
                    ]
                    decoders[schema.id] = official_type.FromString
                else:
                    assert channel.message_encoding == "cdr" and schema.encoding == "ros2msg"
                    decoders[schema.id] = ros2.decoder_for("cdr", schema)
            decode = decoders[schema.id]
            out.setdefault(channel.topic, []).append((message.log_time, decode(message.data)))  # type: ignore[operator]
    return out


def _ns(t: float) -> int:
    return int(round(t * 1e9))


def test_mcap_narration_decodes_as_foxglove_events_and_logs_with_the_segments(mcap_file, segments):
    topics = _read_mcap(mcap_file)
    assert len(segments) > 5
    events = topics["/narration/segments"]
    logs = topics["/narration"]
    assert len(events) == len(logs) == len(segments)
    for seg, (log_time, event), (log_time2, log) in zip(segments, events, logs, strict=True):
        assert log_time == log_time2 == _ns(seg.t_start)
        assert event.start_time.ToNanoseconds() == _ns(seg.t_start)
        assert event.end_time.ToNanoseconds() == _ns(seg.t_stop)
        meta = {kv.key: kv.value for kv in event.metadata}
        assert meta["text"] == seg.text and meta["levels"] == "E3 A2 S2" and meta["kind"] == "segment"
        assert meta["record_ids"] == ",".join(str(i) for i in seg.record_ids)
        assert log.message == seg.text and log.level == Log.INFO and log.name == "narrator"
        assert log.timestamp.ToNanoseconds() == _ns(seg.t_start)
    keys = [kv.key for _, e in events for kv in e.metadata]
    assert len(keys) == len(events) * len(set(keys))  # keys unique within each event


def test_mcap_joint_states_and_tf_place_the_robot_where_forward_kinematics_does(mcap_file, demo):
    topics = _read_mcap(mcap_file)
    episode, robot = demo.episode, demo.robot
    motion = EpisodeMotion(episode, robot)
    idx = motion.sample_indices(rate_hz=30.0)
    states = topics["/joint_states"]
    assert len(states) == len(topics["/tf"]) == idx.size
    assert idx.size > 30 * episode.duration_s * 0.95
    for (log_time, msg), i in zip(states[::50], idx[::50], strict=True):
        assert log_time == _ns(float(episode.t[i]))
        assert list(msg.name) == list(episode.joint_names)
        assert np.allclose(msg.position, episode.joint_positions[i])
    # every link reachable from map through /tf and /tf_static, one parent each
    (static_time, static), *_ = topics["/tf_static"]
    assert static_time == _ns(float(episode.t[0]))
    parents = {t.child_frame_id: t for t in static.transforms}
    k = len(states) // 2
    _, tf = topics["/tf"][k]
    for t in tf.transforms:
        assert t.child_frame_id not in parents
        parents[t.child_frame_id] = t
    links = {f.name for f in robot.model.frames if f.type.name == "BODY"}
    assert links <= set(parents)

    def world(frame: str) -> np.ndarray:
        if frame == "map":
            return np.eye(4)
        tr = parents[frame].transform
        q = tr.rotation
        x, y, z, w = q.x, q.y, q.z, q.w
        T = np.eye(4)
        T[:3, :3] = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
        T[:3, 3] = [tr.translation.x, tr.translation.y, tr.translation.z]
        return world(parents[frame].header.frame_id) @ T

    i = idx[k]
    q = robot.configuration(
        dict(zip(episode.joint_names, episode.joint_positions[i], strict=True)), tuple(episode.base_poses[i])
    )
    for link in sorted(links):
        assert np.allclose(world(link), robot.frame_pose(q, link), atol=1e-6), link
    for name, hand in robot.hands.items():
        assert np.allclose(world(hand.tcp_frame)[:3, 3], robot.tcp_positions(q[None], name)[0], atol=1e-6)


def test_mcap_draws_the_robot_kitchen_and_objects_in_the_3d_panel(mcap_file, demo):
    topics = _read_mcap(mcap_file)
    (_, robot_update), *_ = topics["/robot"]
    geometry = robot_geometry(demo.robot)
    assert len(robot_update.entities) == len(geometry.meshes) > 20
    links = {f.name for f in demo.robot.model.frames}
    for entity, mesh in zip(robot_update.entities, geometry.meshes, strict=True):
        assert entity.frame_locked and entity.frame_id == mesh.link and entity.frame_id in links
        (model,) = entity.models
        assert model.media_type == "model/stl"
        n_triangles = int.from_bytes(model.data[80:84], "little")
        assert n_triangles == mesh.faces.shape[0] and len(model.data) == 84 + 50 * n_triangles
    (_, kitchen), *_ = topics["/kitchen"]
    names = {e.id for e in kitchen.entities}
    assert {f"kitchen/{n}" for n in demo.kitchen.facilities} | {"kitchen/floor"} == names
    carried = [e for _, u in topics["/objects"] for e in u.entities if e.id == "objects/vitaliscereal"]
    z = [e.cubes[0].pose.position.z for e in carried]
    assert len(carried) > 50 and max(z) - min(z) > 0.05  # it is lifted and carried


def test_mcap_carries_each_bookmark_as_a_foxglove_event(tmp_path, capsys):
    from review_app.memory import Memory

    memory = tmp_path / "m.sqlite"
    assert main(["ingest", "--quiet", "--memory", str(memory), str(DEMO)]) == 0
    with Memory.open(memory, create=False) as mem:
        (info,) = mem.episodes()
        t0 = info.t_start
        grasp = mem.add_bookmark(
            info.episode_id, t_from=t0 + 5, t_to=t0 + 9.25, name="the grasp", note="slips <b>?", by="ada"
        )
        drive = mem.add_bookmark(info.episode_id, t_from=t0 + 1, t_to=t0 + 2, name="first drive", by="bo")
    out = tmp_path / "marked.mcap"
    assert main(["export", info.episode_id, "--memory", str(memory), "--rate", "5", "--out", str(out)]) == 0
    assert "/bookmarks 2" in capsys.readouterr().out
    events = _read_mcap(out)["/bookmarks"]
    assert [log_time for log_time, _ in events] == [_ns(t0 + 1), _ns(t0 + 5)]  # in time order
    for b, (_, event) in zip((drive, grasp), events, strict=True):
        assert event.start_time.ToNanoseconds() == _ns(b.t_from)
        assert event.end_time.ToNanoseconds() == _ns(b.t_to)
        meta = {kv.key: kv.value for kv in event.metadata}
        made = dt.datetime.fromtimestamp(b.made_at, dt.UTC).isoformat(timespec="seconds")
        assert meta == {
            "kind": "bookmark",
            "name": b.name,
            "note": b.note,
            "by": b.by,
            "made_at": made,
            "bookmark_id": str(b.id),
            "episode_id": info.episode_id,
        }
    assert {kv.key: kv.value for kv in events[1][1].metadata}["note"] == "slips <b>?"  # as written


def test_export_without_narration_in_the_memory_warns_and_still_writes(tmp_path, capsys):
    out = tmp_path / "x.rrd"
    assert main(["export", str(DEMO), "--out", str(out), "--rate", "5"]) == 0
    captured = capsys.readouterr()
    assert f"wrote {out}" in captured.out and "rerun" in captured.out
    assert out.stat().st_size > 100_000


# ------------------------------------------------------------------ Rerun recording


@pytest.fixture(scope="module")
def rrd_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("export") / "demo.rrd"
    assert (
        main(
            [
                "export",
                str(DEMO),
                "--format",
                "rerun",
                "--levels",
                "3",
                "2",
                "2",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    return out


def _chunks(path: Path) -> dict[str, list[pa.RecordBatch]]:
    out: dict[str, list[pa.RecordBatch]] = {}
    for chunk in RrdReader(path).stream():
        out.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return out


def _times(batches: list[pa.RecordBatch]) -> list[int]:
    """The ``time`` timeline of the rows, epoch nanoseconds."""
    return [v for b in batches for v in b.column("time").cast(pa.int64()).to_pylist()]


def _column(batches: list[pa.RecordBatch], name: str) -> list:
    return [v for b in batches if name in b.schema.names for v in b.column(name).to_pylist()]


def test_rrd_loads_with_rerun_and_holds_the_urdf_joints_base_path_and_narration(rrd_file, demo, segments):
    (recording,) = RrdReader(rrd_file).recordings()
    assert recording.application_id == "review_app" and recording.recording_id == demo.episode_id
    chunks = _chunks(rrd_file)
    robot = demo.robot
    motion = EpisodeMotion(demo.episode, robot)
    joints = [e.joint for e in motion.tree.moving]
    assert set(rerun_entities(robot.name, joints, motion.object_names)) <= set(chunks)
    fixed = {p.removeprefix("/tf_static/") for p in chunks if p.startswith("/tf_static/")}
    assert fixed == {e.joint for e in motion.tree.fixed}  # every joint the model does not move, placed once
    # the URDF: the robot's geometry, rooted at its base link frame
    assert _column(chunks[f"/{robot.name}"], "CoordinateFrame:frame") == [["base_footprint"]]
    visuals = [p for p in chunks if p.startswith(f"/{robot.name}/visual_geometries/")]
    assert len(visuals) >= 60
    assert any(_column(chunks[p], "Asset3D:blob") for p in visuals)
    # every moving joint over time, on the episode's clock
    idx = motion.sample_indices(rate_hz=30.0)
    t_ns = [_ns(float(t)) for t in demo.episode.t[idx]]
    for edge in motion.tree.moving:
        batches = chunks[f"/transforms/{edge.joint}"]
        assert _times(batches) == t_ns
        assert {c[0] for c in _column(batches, "Transform3D:child_frame")} == {edge.child_link}
        assert {c[0] for c in _column(batches, "Transform3D:parent_frame")} == {edge.parent_link}
    base = chunks["/transforms/base"]
    translations = np.array([v[0] for v in _column(base, "Transform3D:translation")])
    assert np.allclose(translations[:, :2], demo.episode.base_poses[idx, :2], atol=1e-6)
    (strip,) = _column(chunks["/world/base_path"], "LineStrips3D:strips")[0]
    assert len(strip) == idx.size
    assert set(_column(chunks["/world/kitchen/facilities"], "Boxes3D:labels")[0]) == set(
        demo.kitchen.facilities
    )
    # the narration: one text log per segment at its start
    texts = [v[0] for v in _column(chunks["/narration"], "TextLog:text")]
    assert texts == [s.text for s in segments]
    assert _times(chunks["/narration"]) == [_ns(s.t_start) for s in segments]
    stops = [v[0] for v in _column(chunks["/narration/segments"], "t_stop")]
    assert np.allclose(stops, [s.t_stop for s in segments])


# ------------------------------------------------------------------ narrated clips


def test_clip_cues_are_cut_to_the_range_and_shown_at_least_the_minimum(demo):
    t0 = float(demo.episode.t[0])
    inside = episode_segments(demo.memory, demo.episode_id, LEVELS, t_from=t0 + 3.0, t_to=t0 + 6.0)
    cues = clip_cues(inside, t0 + 3.0, t0 + 6.0)
    assert cues and all(0.0 <= c.start_s < 3.0 for c in cues)
    assert all(c.stop_s - c.start_s >= MIN_CUE_S - 1e-9 or c.stop_s >= 3.0 for c in cues)
    # the segment under way at the clip's start is on from its first frame
    assert inside[0].t_start < t0 + 3.0 < inside[0].t_stop
    assert cues[0].start_s == 0.0 and cues[0].text == inside[0].text
    assert episode_segments(demo.memory, demo.episode_id, LEVELS, t_from=t0 + 500, t_to=t0 + 501) == []


def _decode(path: Path, width: int, height: int) -> np.ndarray:
    """(N, H, W, 3) frames of a video, decoded by imageio-ffmpeg's ffmpeg (the picture must be W x H)."""
    done = subprocess.run(
        [
            imageio_ffmpeg.get_ffmpeg_exe(),
            "-v",
            "error",
            "-i",
            str(path),
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        capture_output=True,
        check=True,
    )
    return np.frombuffer(done.stdout, dtype=np.uint8).reshape(-1, height, width, 3)


def test_clip_frames_length_and_subtitles_match_the_range(demo, tmp_path):
    t0 = float(demo.episode.t[0])
    t_from, t_to = t0 + 3.0, t0 + 6.0
    settings = ClipSettings(width=320, height=180, fps=10.0)
    segs = episode_segments(demo.memory, demo.episode_id, LEVELS, t_from=t_from, t_to=t_to)
    seen = []
    report = render_clip(
        tmp_path / "clip.mp4",
        episode=demo.episode,
        robot=demo.robot,
        kitchen=demo.kitchen,
        segments=segs,
        t_from=t_from,
        t_to=t_to,
        settings=settings,
        progress=lambda done, total: seen.append((done, total)),
    )
    assert seen[-1] == (30, 30) and len(seen) == 30
    assert (report.n_frames, report.duration_s) == (30, 3.0)
    assert imageio_ffmpeg.count_frames_and_secs(str(report.path)) == (30, 3.0)
    # the .srt beside it: the same cues, timed from the clip's start
    subs = list(srt.parse(report.srt_path.read_text()))
    assert report.srt_path == tmp_path / "clip.srt"
    assert [s.content for s in subs] == [c.text for c in report.cues] == [s.text for s in segs]
    for sub, cue in zip(subs, report.cues, strict=True):
        assert abs(sub.start.total_seconds() - cue.start_s) <= 0.0011
        assert abs(sub.end.total_seconds() - cue.stop_s) <= 0.0011
        assert 0.0 <= cue.start_s < report.duration_s
    # burnt in: a frame differs from the plain replay in the subtitle band exactly while a cue is on
    camera = clip_camera(
        EpisodeMotion(demo.episode, demo.robot), demo.kitchen, t_from, t_to, width=320, height=180
    )
    plain = ReplayRenderer(
        EpisodeMotion(demo.episode, demo.robot), demo.kitchen, camera, path_span=(t_from, t_to)
    )
    decoded = _decode(report.path, 320, 180)
    shown, expected = [], []
    for k, (frame, t) in enumerate(zip(decoded.astype(int), frame_times(t_from, t_to, 10.0), strict=True)):
        band = slice(110, 172)
        diff = np.abs(frame[band] - plain.render(float(t))[band].astype(int)).mean()
        shown.append(diff > 12)
        expected.append(any(c.start_s <= k / 10 < c.stop_s for c in report.cues))
    assert shown == expected
    assert True in shown and False in shown


def test_clip_command_shows_progress_and_writes_mp4_and_srt(tmp_path, capsys):
    out = tmp_path / "sub" / "clip.mp4"
    args = ["clip", str(DEMO), "--from", "3", "--to", "0:05.5", "--levels", "2", "2", "2"]
    assert main([*args, "--out", str(out), "--fps", "8", "--size", "256x144"]) == 0
    captured = capsys.readouterr()
    assert "20/20" in captured.err  # the progress bar reached the last frame
    assert f"wrote {out} (20 frames, 2.50 s at 8 fps, 256x144)" in captured.out
    assert imageio_ffmpeg.count_frames_and_secs(str(out)) == (20, 2.5)
    assert list(srt.parse(out.with_suffix(".srt").read_text()))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--from", "20", "--to", "10"],
            "--to (10.000 s from the episode's start) must be after --from (20.000 s)",
        ),
        (
            ["--from", "30", "--to", "40"],
            "outside episode pick_and_place-armar3-seed0-1490757883, which lasts 33.400 s",
        ),
        (["--from", "soon"], "--from 'soon' is not a time: give seconds from the episode's start"),
        (["--levels", "4", "2", "2"], "semantic level must be an integer from 1 to 3, got 4"),
        (["--fps", "0"], "clip frame rate must be from 1 to 60 frames a second, got 0.0"),
        (["--size", "321x180"], "clip width must be an even number of pixels from 64 to 4096, got 321"),
    ],
)
def test_clip_refuses_bad_input_with_a_message(args, message, tmp_path, capsys):
    assert main(["clip", str(DEMO), *args, "--out", str(tmp_path / "c.mp4")]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "c.mp4").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--out", "x.json"], "cannot tell the format from 'x.json': give --format foxglove or rerun"),
        (
            ["--format", "foxglove", "--out", "x.rrd"],
            "--format foxglove writes a .mcap file; --out is 'x.rrd'",
        ),
        (["--out", "x.mcap", "--rate", "-1"], "--rate must be from 0 (every sample) to 1000 Hz, got -1.0"),
    ],
)
def test_export_refuses_bad_input_with_a_message(args, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["export", str(DEMO), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_export_and_clip_name_a_missing_episode_and_unknown_ids(tmp_path, capsys, demo):
    assert main(["export", str(tmp_path / "gone.mcap"), "--out", str(tmp_path / "x.mcap")]) == 2
    assert "episode file not found:" in capsys.readouterr().err
    memory = Path(demo.memory.path)
    assert main(["clip", "nosuch", "--memory", str(memory), "--out", str(tmp_path / "c.mp4")]) == 2
    err = capsys.readouterr().err
    assert "unknown episode 'nosuch'" in err and demo.episode_id in err


def test_clip_times_count_from_the_episode_start_or_are_iso_times():
    start = dt.datetime(2017, 3, 29, 3, 24, 43, tzinfo=dt.UTC).timestamp()
    assert clip_time("12.5", episode_start=start, timezone="UTC", what="--from") == start + 12.5
    assert clip_time("1:02.5", episode_start=start, timezone="UTC", what="--from") == start + 62.5
    assert clip_time("1:00:00", episode_start=start, timezone="UTC", what="--from") == start + 3600
    iso = clip_time("2017-03-28T23:24:53", episode_start=start, timezone="America/New_York", what="--to")
    assert iso == start + 10.0
    with pytest.raises(QueryError, match="--to '-3' is not a time in the episode"):
        clip_time("-3", episode_start=start, timezone="UTC", what="--to")


def test_benchmark_smoke():
    from benchmarks import BENCH_MODULES
    from benchmarks.clip_speed import run

    assert "clip_speed" in BENCH_MODULES
    figures = run(quick=True)
    assert figures["clip_frames"] == 40.0 and figures["budget_clip_wall_s_for_30s"] == 60.0
    assert float(figures["clip_wall_s"]) > 0 and float(figures["export_rerun_mb"]) > 0.1
