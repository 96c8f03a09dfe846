"""What the FANUC TP program does: per leg the program this plug-in's virtual controller
(controller.py) predicts fastest, chosen by gen2pac's rule (gen2pac.targets.choice), and the
template context.

Every planned point is a position ``P[k]`` (k = 1, 2, ... in J-table order). Candidates per leg:
the naive program (``J P[goal] 100% FINE``, via points ``CNT100``) and chains of K = 2, 3, ...
planned nodes with ``CNT100`` at 100 %, ``FINE`` at the goal. The program: ``J P[1] <approach>%
FINE`` to reach the start, then every leg's chosen moves and its actions (``DO[n]=ON|OFF``,
``WAIT DI[n]=ON|OFF``, ``WAIT t(sec)``).
"""

from __future__ import annotations

from gen2pac.errors import UserError
from gen2pac.targets.base import execution_context, fmt, safe_text, six_axes
from gen2pac.targets.choice import Candidate, ProgramChoice, chains, choose_leg, naive_candidate
from gen2pac_fanuc import controller
from gen2pac_fanuc.read import TpAction, TpMove, TpProgram


def points_table(target, program) -> dict[int, tuple[float, ...]]:
    """P index -> the robot's joint angles as written (degrees)."""
    n = len(program.joint_names)
    return {k + 1: tuple(float(v) for v in vals[:n])
            for k, vals in enumerate(six_axes(target, program, fmt(0.0, target.decimals)))}


def leg_moves(leg, cand: Candidate) -> list[TpMove]:
    nodes = [leg.points[k] + 1 for k in cand.nodes]
    return [TpMove(p, 100, "FINE" if i == len(nodes) - 1 else "CNT100") for i, p in enumerate(nodes) if i > 0]


def actions(leg) -> list[TpAction]:
    out = []
    for a in leg.actions:
        if a.kind == "wait":
            out.append(TpAction("SEC", seconds=float(fmt(a.seconds, 2))))
            continue
        if not isinstance(a.signal, int):
            raise UserError(f"fanuc-tp: I/O {a.signal!r} must be a number (DO[n] / DI[n]); give output = n / input = n")
        out.append(TpAction("DO" if a.kind == "output" else "DI", a.signal, a.on))
    return out


def _candidates(leg) -> list[Candidate]:
    naive = naive_candidate(leg).nodes
    return [Candidate(nodes, {"term": "CNT100"}) for nodes in chains(len(leg.points), keep=leg.via_positions)
            if nodes != naive]


def choose(program, options) -> tuple[ProgramChoice]:
    from gen2pac_fanuc import TP

    robot, params = options.robot, options.params
    table = points_table(TP, program)

    def source(statements) -> TpProgram:
        return TpProgram(name=program.name, points=table, statements=list(statements))

    legs = []
    for leg in program.legs:
        start = TpMove(leg.points[0] + 1, 100, "FINE")

        def predict(cand, leg=leg, start=start):
            return controller.predict(source([start, *leg_moves(leg, cand)]), robot, params)

        forced = Candidate(tuple(range(len(leg.points))), {"term": "CNT100"}, forced=True) if options.forced else None
        legs.append(choose_leg(leg.index, _candidates(leg), naive_candidate(leg), predict, leg.path,
                               options.path_tolerance_deg, forced))
    body = [TpMove(1, program.approach_speed_pct, "FINE")]
    naive_body = list(body)
    for leg, choice in zip(program.legs, legs):
        body += leg_moves(leg, choice.candidate) + actions(leg)
        naive_body += leg_moves(leg, naive_candidate(leg)) + actions(leg)
    src = source(body)
    return (ProgramChoice(program.name, tuple(legs), src, controller.predict(src, robot, params),
                          controller.predict(source(naive_body), robot, params), controller.MODEL),)


def context_extra(target, program, ctx: dict, choices) -> dict:
    """The /MN lines (numbered), the /POS positions and the predicted times."""
    (choice,) = choices
    lines = [f"! {safe_text(program.name)}: gen2pac {ctx['version']}"]
    for st in choice.source.statements:
        if isinstance(st, TpMove):
            lines.append(f"J P[{st.point}] {st.speed:g}% {st.term}")
        elif st.kind == "SEC":
            lines.append(f"WAIT {fmt(st.seconds, 2)}(sec)")
        elif st.kind == "DO":
            lines.append(f"DO[{st.io}]={'ON' if st.on else 'OFF'}")
        else:
            lines.append(f"WAIT DI[{st.io}]={'ON' if st.on else 'OFF'}")
    mn = [{"no": f"{k + 1:4d}", "text": text, "motion": text.startswith("J ")} for k, text in enumerate(lines)]
    n = len(program.joint_names)
    positions = []
    for k, vals in sorted(points_table(target, program).items()):
        joints = [f"J{j + 1}={fmt(v, target.decimals):>10} deg" for j, v in enumerate(vals[:n])]
        positions.append({"index": str(k), "rows": [",\t".join(joints[i:i + 3]) for i in range(0, n, 3)]})
    motions = [{"label": r.label, "start": fmt(r.start_s, 3), "end": fmt(r.end_s, 3), "detail": safe_text(r.detail)}
               for r in choice.prediction.motions]
    return {"mn": mn, "line_count": str(len(mn)), "positions": positions, "motions": motions,
            "x": execution_context(choice, program.duration_s)}
