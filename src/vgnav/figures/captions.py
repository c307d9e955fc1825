"""What each figure shows: its title, what the paper's figure shows, what vgnav's shows and what differs
(:data:`CAPTIONS`; the numbers in braces are filled in from the model by
:meth:`~vgnav.figures.paper.PaperFigures.caption`)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Caption", "CAPTIONS"]


@dataclass(frozen=True)
class Caption:
    """A figure's ``title`` and what ``paper`` (its figure), ``vgnav`` (ours) show and what ``differs``."""

    title: str
    paper: str
    vgnav: str
    differs: str


CAPTIONS = {
    "fig3": Caption(
        "Fig. 3: initial and desired view of the wall/floor line",
        "An image pair from a possible initial and the final configuration of wall following: the straight line "
        "where the ground plane meets the vertical wall plane, the feature wall following servos on.",
        "The rendered camera (tilted down {tilt:.0f} deg, {width} x {height} px) on the Fig. 4 wall, {distance:g} m "
        "desired distance: left from Fig. 4's first start (heading {heading:g} deg, {offset:.0f} mm off the "
        "desired line, away from the wall), right from the desired pose (on the desired line, heading along the "
        "wall, pan 0). Over each: the line segments the detector finds in the whole image ({n_initial} and "
        "{n_desired}), the wall/floor line the robot's recognition names ({wall}), and the desired line "
        "s_d = (rho_d, theta_d), projected from the desired pose, dashed. Initially {initial}; in the desired "
        "view {desired}.",
        "Rendered images (flat textured floor and walls, Gaussian noise of {noise:g} grey levels, {blur:g} px "
        "blur), not camera images; the paper does not give its two poses, these are ours; the recognition "
        "predicts the line from the true pose (in a run, from odometry)."),
    "fig5": Caption(
        "Fig. 5: initial and desired view of the doorway",
        "A sample view of a doorway from an initial and the desired configuration of door servoing: the doorway "
        "is two points at the same height above the ground on the door frame.",
        "The rendered camera (tilted down {tilt:.0f} deg for door servoing, {width} x {height} px) before a "
        "{door:g} m doorway in a 0.1 m wall: left from a start {start_x:.1f} m before the doorway and "
        "{start_y:.1f} m beside its axis, facing its wall (the posts {start_angle:.1f} deg apart as seen), right "
        "from door servoing's setpoint on the axis {setpoint:.2f} m before it (the posts {setpoint_angle:.0f} deg "
        "apart), facing it, pan 0. Over each: the line segments detected ({n_initial} and {n_desired}), the "
        "two posts (the door frame's inner edges where they meet the floor) the robot's recognition names A and "
        "B, and the desired post images s_d, projected from the setpoint, as circles. Initially {initial}; in "
        "the desired view {desired}.",
        "Rendered images (Gaussian noise of {noise:g} grey levels, {blur:g} px blur), not camera images; the two "
        "points are the frame's floor contacts (both at height 0), so the camera looks down for them (the paper "
        "gives no height); the paper gives neither pose, these are ours; the recognition predicts the doorway "
        "from the true pose."),
    "fig4": Caption(
        "Fig. 4: wall following from four initial headings",
        "Trajectories of wall following from initial headings of -30, -120, 0 and -90 deg, recorded from odometry "
        "on the robot: four panels, both axes in millimetres and scaled differently, the desired line dashed; "
        "the robot aligns with it and stops at the set position.",
        "The same four headings in simulation (`vgnav servo wall`): the default robot on a 12 m wall, "
        "1.5 m desired distance, starting {offsets} off the desired line; its path in millimetres along the wall "
        "from the start and across from the desired line, one panel per heading in the paper's order. {facts}",
        "Simulated with the geometric sensor and true poses, not odometry; the paper's start offsets are not "
        "given, these are ours; the control law has a theta term besides the paper's w = -k (rho - rho_d) "
        "(without it the lateral error shrinks by e only every several metres)."),
    "fig6": Caption(
        "Fig. 6: the places of doorway D1",
        "The visibility region of a 1 m doorway: two horopters (60 deg, the field of view, and 10 deg, for the "
        "10 m range) intersected with the two posts' visibility polygons (dark), the front half-plane only; the "
        "restricted region striped.",
        "Doorway D1 of the office ({width:.2f} m): both sides' places (hatched), each between the "
        "{alpha_min:.0f} deg and {alpha_max:.0f} deg horopters (angles labelled), where both posts are in sight "
        "(grey), within the {range:g} m range and beyond the near limit round each post ({near:.2f} m); the field "
        "of view at the near horopter, the posts and door servoing's setpoints ({setpoint:.0f} deg).",
        "Both sides, one place each (the paper draws one); places keep the robot's clearance ({clearance:g} m) off "
        "the walls and need the straight way to the setpoint clear; the near limit (a post leaving the image's "
        "top edge) is vgnav's; the door is {width:.2f} m, not 1 m; the paper ties 10 deg to its 10 m range, but "
        "the {alpha_min:.0f} deg horopter lies within {far:.1f} m of this door (5.7 m of a 1 m one), so the range "
        "does not bind."),
    "fig7": Caption(
        "Fig. 7: the approachability region of corner C2",
        "The approachability region of a corner: the visibility regions (striped) of the two walls leading to "
        "it; the camera is tilted down, so a wall is seen only from near it, within the sensor's range.",
        "Corner C2 of room R1: the places of following its walls W2 and W3 towards it (hatched: where at least "
        "1 m of the wall/floor line is seen whole, within range, and wall following has room to run to its stop "
        "point 1 m before the corner), the walls' whole bands (light), the lines followed and, from a pose of "
        "each place, the way wall following takes.",
        "vgnav's bands are computed (a piece of the line seen under at least {min_angle:.1f} deg, beyond the "
        "camera's nearest floor distance {near:.2f} m) and widen with the wall's length, so in a 6.8 x 4.8 m "
        "room they reach across it rather than hugging the wall; each wall has a place per travel direction, "
        "and only the one towards the corner is drawn."),
    "fig8": Caption(
        "Fig. 8: door servoing, then wall following to a corner",
        "Landmarks of the lab's 2-D map; the gateway between a doorway's visibility region and a wall's "
        "(checkered); starting in the doorway's region the robot servos on the door, then follows the wall, "
        "aligns with it and approaches the corner.",
        "A run on the office from room R1 (at {start}) to corner C24 at the corridor's west end: {texts}; the "
        "places the strategies ran from (hatched), the gateways they handed over in (checkered, labelled as in "
        "Fig. 9), the executed path with the camera's view cones. {facts}",
        "Simulated (geometric sensor), not recorded; vgnav's door servoing passes through the doorway, so the "
        "hand-over to the wall is in a gateway beyond it (the wall's place with another landmark's), not at "
        "the door's setpoint."),
    "fig9": Caption(
        "Fig. 9: the gateways where the plans hand over",
        "The gateway regions, which are the nodes of the place graph; some gateways omitted for clarity.",
        "The hand-over gateways of two plans on the office (Fig. 8's, R1 to corner C24, and the demo's, R1 to "
        "R3), labelled G<k> in the order `vgnav places default --json` lists the gateways, with their two places, "
        "over all places (faint).",
        "The office has {n_gateways} gateways, and they overlap (a room's every point lies in several walls' "
        "places): the other {omitted} are omitted for clarity, as in the paper; "
        "`vgnav places default --gateways --plot FILE` draws them all."),
    "fig10": Caption(
        "Fig. 10: the place graph of the two plans",
        "The place graph of the lab's landmarks: nodes are gateways (G1 ...), edges servoing strategies; G2 is "
        "the gateway between the door and the wall leading to two corners, G2 to G5 a wall following (the path "
        "of Fig. 8); some nodes and edges omitted for clarity.",
        "The place graph of Fig. 9's plans: a node per start place and hand-over gateway, named by its places "
        "(G<k> as in Fig. 9), each edge labelled with the task expression of the strategy that takes the robot "
        "from one node to the next; after the door D1 the plans branch, to a corner (Fig. 8) and along the "
        "corridor.",
        "A subgraph: the office's whole graph has {n_places} places, {n_gateways} gateways and {n_edges} "
        "strategy edges (`vgnav graph default --plot FILE` draws it); the start is a place, and a pose goal is "
        "reached by a last stretch on pose fixes, drawn dashed."),
}
