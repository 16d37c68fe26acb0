"""`stagefight motions`: build, import, describe and export motion libraries.

    stagefight motions build boxing|sword|running [--score]
    stagefight motions import FILES... --as NAME [--annotations FILE]... [--scale F] [--vocabulary V] [--parts FILE]
    stagefight motions info NAME
    stagefight motions annotate NAME -o FILE|DIR
    stagefight motions preview NAME -o DIR [--tag TAG]...
    stagefight motions export NAME --bvh DIR [--tag TAG]...

Libraries live in the cache and come through the motion package's front door
(``runtime.motion.libraries``); building shows its progress on stderr;
everything a user can get wrong is a ``StagefightError``.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter, defaultdict
from pathlib import Path

from . import options

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("motions", help="build, import, describe and export motion libraries",
                       description="Motion libraries: the actions of one performer and their motion graph.")
    p.set_defaults(run=lambda _a: (p.print_help(), 2)[1])
    msub = p.add_subparsers(dest="motions_command", metavar="SUBCOMMAND")

    b = msub.add_parser("build", help="build (or check the cache of) a library",
                        description="Build a motion library, generating the built-in sessions on first use.")
    b.add_argument("name", metavar="LIBRARY", help="boxing, sword, running or an imported library")
    b.add_argument("--score", action="store_true",
                   help="run the analyzer on the sessions and score it against their annotations")
    b.add_argument("--cache", metavar="DIR", help="cache directory (default $STAGEFIGHT_CACHE or .cache/)")
    b.set_defaults(run=_build)

    i = msub.add_parser("import", help="import BVH files as a library",
                        description="Import BVH files as a motion library: the analyzer cuts them into actions; "
                                    "an annotation file amends or replaces its cut.")
    i.add_argument("files", nargs="+", metavar="FILE", help="BVH files of one performer (one skeleton)")
    i.add_argument("--as", dest="as_name", required=True, metavar="NAME", help="the library's name")
    i.add_argument("--annotations", action="append", default=[], metavar="FILE",
                   help="an annotation file for one of the sessions (repeatable)")
    i.add_argument("--scale", type=options.scale, metavar="F", help="metres per file unit (default: the units rule)")
    i.add_argument("--vocabulary", choices=("boxing", "sword", "running"),
                   help="whose action tags to label with (default: guessed from the skeleton and names)")
    i.add_argument("--parts", metavar="FILE", help="a body-part override file")
    i.add_argument("--cache", metavar="DIR")
    i.set_defaults(run=_import)

    n = msub.add_parser("info", help="describe a library", description="Actions, durations, the graph, speeds.")
    n.add_argument("name", metavar="NAME")
    n.add_argument("--cache", metavar="DIR")
    n.set_defaults(run=_info)

    a = msub.add_parser("annotate", help="write an editable draft of a library's actions",
                        description="Write every action of a library as an annotation file per session (times, "
                                    "kind, tags, attack and defence fields), to correct by hand and import again "
                                    "with --annotations.")
    a.add_argument("name", metavar="NAME")
    a.add_argument("-o", "--output", required=True, metavar="PATH",
                   help="the file (a library of one session) or a folder (one file per session)")
    a.add_argument("--cache", metavar="DIR")
    a.set_defaults(run=_annotate)

    v = msub.add_parser("preview", help="draw a contact sheet per action (PNG) to check the cut by eye",
                        description="Draw every action (or those with all the given tags) as a contact sheet: a "
                                    "row of stick figures over the action's time, its path on the floor, its kind, "
                                    "tags and times; correct what is wrong with motions annotate.")
    v.add_argument("name", metavar="NAME")
    v.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the sheets (NAME_OF_ACTION.png)")
    v.add_argument("--tag", action="append", default=[], metavar="TAG", help="only actions with this tag (repeatable)")
    v.add_argument("--cache", metavar="DIR")
    v.set_defaults(run=_preview)

    e = msub.add_parser("export", help="write a library's actions as BVH clips",
                        description="Write every action (or those with all the given tags) as a BVH file.")
    e.add_argument("name", metavar="NAME")
    e.add_argument("--bvh", required=True, metavar="DIR", help="folder for the clips")
    e.add_argument("--tag", action="append", default=[], metavar="TAG", help="only actions with this tag (repeatable)")
    e.add_argument("--cache", metavar="DIR")
    e.set_defaults(run=_export)


def _load(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    from runtime.motion.libraries import load_library

    return load_library(args.name, cache_dir=args.cache)


def _build(args: argparse.Namespace) -> int:
    lib = _load(args)
    print(f"{lib.name}: {len(lib.actions)} actions, {lib.graph.number_of_nodes()} graph nodes, "
          f"{len(lib.table)} combination pairs, top speed {lib.top_speed:.2f} m/s")
    for w in lib.meta.get("warnings", []):
        print(f"warning: {w}")
    if args.score:
        _score(args.name, args.cache)
    return 0


def _score(name: str, cache: str | None) -> None:
    from runtime.errors import LibraryError
    from runtime.motion import analyzer, bvh
    from runtime.motion.annotations import read_resampled
    from runtime.motion.bodyparts import map_body_parts
    from runtime.motion.build import FPS, guess_vocabulary, merge_takes
    from runtime.motion.libraries import combined_names, inputs_for
    from runtime.motion.signals import facing_calibration, signals
    from runtime.motion.vocabulary import BUILTIN

    spec = inputs_for(name, cache_dir=cache)
    pairs = [(b, a) for b, a in zip(spec.bvh, spec.annotations) if a is not None]
    if not pairs:
        raise LibraryError(f"library {name!r} has no annotation files to score the analyzer against")
    total = None
    print("analyzer scores (boundaries within 5 frames; labels = base tags):")
    print(f"  {'session':24s} {'actions':>7s} {'found':>6s} {'precision':>9s} {'recall':>7s} {'labels':>7s} {'category':>8s}")
    voc = None
    loaded = [bvh.load(b, scale=spec.scale, fps=FPS) for b, _ in pairs]
    loaded = merge_takes(name, loaded, [b.name for b, _ in pairs])
    if all(n in BUILTIN for n in (combined_names(name) or [name])):
        for m in loaded:  # the built-in libraries' generated sessions keep their rules (classify.capture_rate)
            m.meta["generated"] = True
    parts = map_body_parts(loaded[0].skeleton, spec.overrides) if spec.overrides else None
    head_forward = facing_calibration(loaded, parts or map_body_parts(loaded[0].skeleton))
    for (b, a), m in zip(pairs, loaded):
        sig = signals(m, parts, head_forward=head_forward)
        voc = voc or spec.vocabulary or guess_vocabulary(name, [m], sig.parts, [b.name])
        truth = read_resampled(a, FPS, float(m.meta.get("file_fps", FPS)), m.frame_count, None)
        pred = analyzer.analyze(m, vocabulary=voc, sig=sig)
        s = analyzer.score(pred, truth)
        total = s if total is None else total.add(s)
        print(f"  {b.name:24s} {s.truth:7d} {s.predicted:6d} {s.precision:9.3f} {s.recall:7.3f} "
              f"{s.label_accuracy:7.3f} {s.category_accuracy:8.3f}")
    assert total is not None
    print(f"  {'all':24s} {total.truth:7d} {total.predicted:6d} {total.precision:9.3f} {total.recall:7.3f} "
          f"{total.label_accuracy:7.3f} {total.category_accuracy:8.3f}")
    if total.confusion:
        worst = sorted(total.confusion.items(), key=lambda kv: (-kv[1], kv[0]))[:8]
        print("  most confused (true -> predicted): " + ", ".join(f"{t}->{p} {n}" for (t, p), n in worst))


def _import(args: argparse.Namespace) -> int:
    from compiler.constants import BUILTIN_STYLES
    from runtime.motion.build import missing_kinds
    from runtime.motion.libraries import check_import_name, import_library

    check_import_name(args.as_name, reserved=BUILTIN_STYLES)
    lib = import_library(args.as_name, args.files, annotations=args.annotations, scale=args.scale,
                         vocabulary=args.vocabulary, overrides=args.parts, cache_dir=args.cache)
    durations = [(a.frames - 1) / lib.fps for a in lib.actions]
    print(f"imported {lib.name}: {len(args.files)} file(s) -> {len(lib.actions)} actions "
          f"({min(durations):.2f}-{max(durations):.2f} s), {lib.graph.number_of_nodes()} graph nodes "
          f"(vocabulary {lib.meta.get('vocabulary')})")
    for w in lib.meta.get("warnings", []):
        print(f"warning: {w}")
    missing = missing_kinds(lib)
    if missing:
        print(f"warning: {lib.name} has {', '.join(missing)}: a character fighting with it "
              + ("cannot be planned (check refuses the story)" if "nothing a character can choose" in missing
                 else "lacks these moves"))
    return 0


def _info(args: argparse.Namespace) -> int:
    import networkx as nx

    from runtime.motion.build import missing_kinds
    from runtime.motion.vocabulary import FORCED_ONLY

    lib = _load(args)
    fps = lib.fps
    dur = [(a.frames - 1) / fps for a in lib.actions]
    total = sum(dur)
    out = sys.stdout
    length = f"{total / 60:.1f} min" if total >= 120 else f"{total:.1f} s"
    out.write(f"{lib.name}: {len(lib.actions)} actions, {length} of motion at {fps:g} fps "
              f"(vocabulary {lib.meta.get('vocabulary')}, sessions: {', '.join(lib.meta.get('sessions', []))})\n")
    out.write(f"  skeleton: {lib.skeleton.joint_count} joints; body parts: {', '.join(lib.part_names)}\n")
    cats = Counter(a.category for a in lib.actions)
    out.write("  categories: " + ", ".join(f"{c} {cats[c]}" for c in ("attack", "defence", "transition", "reaction")
                                           if cats[c]) + "\n")
    borrowed = lib.meta.get("borrowed")
    if borrowed:  # issue 12 item 6 (runtime.motion.borrow)
        out.write(f"  reactions: {borrowed['actions']} borrowed from {borrowed['from']} "
                  f"({', '.join(borrowed['kinds'])}), retargeted to this skeleton\n")
    by_tag: dict[str, list[float]] = defaultdict(list)
    cat_of = {}
    for a, d in zip(lib.actions, dur):
        by_tag[a.base].append(d)
        cat_of[a.base] = a.category
    out.write(f"  {'tag':14s} {'category':10s} {'actions':>7s} {'mean s':>7s} {'min s':>6s} {'max s':>6s}\n")
    for tag in sorted(by_tag, key=lambda t: (("attack", "defence", "transition", "reaction").index(cat_of[t]), t)):
        ds = by_tag[tag]
        out.write(f"  {tag:14s} {cat_of[tag]:10s} {len(ds):7d} {sum(ds) / len(ds):7.2f} {min(ds):6.2f} {max(ds):6.2f}\n")
    g = lib.graph
    sccs = sorted(nx.strongly_connected_components(g), key=len, reverse=True)
    out.write(f"  graph: {g.number_of_nodes()} nodes, {g.number_of_edges()} edges (actions); "
              f"{len(sccs)} strongly connected component(s) of {', '.join(str(len(c)) for c in sccs[:5])} node(s)\n")
    for n in sorted(g.nodes):
        outs = [lib.actions[k] for _, _, k in g.out_edges(n, keys=True)]
        choosable = sum(1 for a in outs if a.base not in FORCED_ONLY)
        top = Counter(a.base for a in outs).most_common(4)
        out.write(f"    node {n}: {len(outs)} out ({choosable} choosable), {g.in_degree(n)} in; "
                  + ", ".join(f"{t} {k}" for t, k in top) + "\n")
    dropped = lib.meta.get("dropped", {})
    if dropped:
        out.write(f"  dropped from the graph: {len(dropped)} action(s)\n")
    out.write(f"  top speed {lib.top_speed:.2f} m/s; attack range {lib.attack_range:.2f} m; "
              f"defence range {lib.defence_range:.2f} m\n")
    n_att = sum(1 for a in lib.actions if a.attack is not None)
    n_def = sum(1 for a in lib.actions if a.defence is not None)
    out.write(f"  combination table: {len(lib.table)} (defence, attack) pairs with S > 0 "
              f"of {n_def} defences x {n_att} attacks\n")
    missing = missing_kinds(lib)
    if missing:
        out.write(f"  missing: {', '.join(missing)}\n")
    for w in lib.meta.get("warnings", []):
        out.write(f"  warning: {w}\n")
    return 0


def _annotate(args: argparse.Namespace) -> int:
    from runtime.errors import LibraryError
    from runtime.files import atomic_write_text
    from runtime.motion.annotations import ActionAnnotation, HEADER, format_line

    from .outputs import check_output_dir, check_output_file

    out = Path(args.output)
    # Before the library is loaded (or built): the folder the output goes in can be written.
    if out.is_dir():
        check_output_dir(out, [], what="annotation files")
    else:
        check_output_dir(out.parent, [out.name], what="annotation file")
    lib = _load(args)
    sessions: dict[str, list[tuple[int, int, object]]] = {s: [] for s in lib.meta.get("sessions", [])}
    for a in lib.actions:
        where, _, span = a.source.rpartition(":")
        lo, _, hi = span.partition("-")
        if where and lo.isdigit() and hi.isdigit():
            sessions.setdefault(where, []).append((int(lo), int(hi), a))
    sessions = {k: sorted(v, key=lambda t: t[0]) for k, v in sessions.items() if v}
    if not sessions:
        raise LibraryError(f"library {lib.name!r} records no session frames for its actions")
    if len(sessions) > 1 and out.suffix:
        raise LibraryError(f"library {lib.name!r} has {len(sessions)} sessions: give a folder for their "
                           f"annotation files, not {out.name}")
    # One session: the file named (or one file in a folder that exists); several: one file each in a folder.
    into_folder = len(sessions) > 1 or out.is_dir()
    names = [Path(name).stem + ".annotations.txt" for name in sessions]
    if into_folder:
        check_output_dir(out, names, what="annotation files")
        out.mkdir(parents=True, exist_ok=True)
    else:
        check_output_file(out, what="annotation file")
    for name, acts in sessions.items():
        lines = [HEADER, f"# session {name}, {lib.fps:g} fps; frames are 0-based, end exclusive",
                 f"# draft of library {lib.name!r}: correct what is wrong, then "
                 "stagefight motions import ... --annotations THIS_FILE",
                 "# start end   base          category [modifiers] [key=value fields]"]
        at = acts[0][0]
        if at > 0:
            lines.append(format_line(ActionAnnotation(0, at, "guard", "transition"))
                         + "  # not in the library (a rest pose or dropped): check it")
        for lo, hi, a in acts:
            if lo > at:
                lines.append(format_line(ActionAnnotation(at, lo, "guard", "transition"))
                             + "  # dropped from the motion graph: check it")
            att, dfc = a.attack, a.defence  # type: ignore[attr-defined]
            ann = ActionAnnotation(
                lo, hi, a.base, a.category, tuple(t for t in a.tags[2:]),  # type: ignore[attr-defined]
                part=att.striking_part if att else None, targets=att.targets if att else (),
                covers=dfc.positions if dfc else (),
                directions=att.directions if att else dfc.directions if dfc else (),
                active=(lo + att.active[0], lo + att.active[1]) if att else None,
                impact=att.impact_speed if att else None)
            lines.append(format_line(ann))
            at = max(at, hi)
        path = out / (Path(name).stem + ".annotations.txt") if into_folder else out
        atomic_write_text(path, "\n".join(lines) + "\n")
    print(f"wrote {len(sessions)} annotation file(s) of {lib.name} to {out}")
    return 0


def _preview(args: argparse.Namespace) -> int:
    from runtime.errors import LibraryError
    from runtime.render.preview import contact_sheets, sheet_name

    from .outputs import check_output_dir

    folder = Path(args.output)
    check_output_dir(folder, [], what="contact sheets")  # before the library is loaded (or built)
    lib = _load(args)
    want = set(args.tag)
    chosen = [a for a in lib.actions if want <= set(a.tags)]
    if not chosen:
        raise LibraryError(f"no action of {lib.name!r} carries all of the tags {', '.join(sorted(want))}")
    check_output_dir(folder, [sheet_name(a) for a in chosen], what="contact sheets")
    folder.mkdir(parents=True, exist_ok=True)
    contact_sheets(lib, chosen, folder)
    print(f"wrote {len(chosen)} contact sheet(s) of {lib.name} to {folder}")
    return 0


def _export(args: argparse.Namespace) -> int:
    import numpy as np

    from runtime.motion import bvh
    from runtime.motion import rotations as R
    from runtime.motion.skeleton import Motion, floor_to_world

    from .outputs import check_output_dir

    lib = _load(args)
    folder = Path(args.bvh)
    want = set(args.tag)
    chosen = [a for a in lib.actions if want <= set(a.tags)]
    if not chosen:
        from runtime.errors import LibraryError

        raise LibraryError(f"no action of {lib.name!r} carries all of the tags {', '.join(sorted(want))}")
    check_output_dir(folder, [f"{a.name}.bvh" for a in chosen], what="BVH clips")
    folder.mkdir(parents=True, exist_ok=True)
    theta = -np.pi / 2  # clips start at the origin facing +Z, as BVH tools expect
    c, s = np.cos(theta), np.sin(theta)
    for a in chosen:
        rows = lib.rows(a.index)
        uv = lib.root[rows, :2].astype(float)
        floor = np.stack([c * uv[:, 0] - s * uv[:, 1], s * uv[:, 0] + c * uv[:, 1]], axis=1)
        root = floor_to_world(floor, lib.root_height[rows].astype(float))
        rot = lib.rotations[rows].astype(float)
        rot[:, 0] = R.qmul(R.yaw(np.full(len(rot), theta)), rot[:, 0])
        bvh.save(folder / f"{a.name}.bvh", Motion(lib.skeleton, lib.fps, root, R.normalize(rot), a.name))
    print(f"wrote {len(chosen)} clip(s) of {lib.name} to {folder}")
    return 0
