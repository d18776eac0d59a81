"""Which publisher of a topic a node listens to: the one it is paired with (pure, no rclpy).

walker_sim steps only on the joint_commands of one controller, and cpg_controller applies
only the cpg/drive of one supervisor. Each sample comes with its publisher's GID
(`cpg_walker.ros.info_subscription`); the node pairs with the publisher of the first sample it
accepts (for walker_sim a valid command with the awaited stamp), refuses and counts the
samples of every other publisher, and gives the pairing up when the paired publisher leaves
the graph or stays silent for longer than the node's timeout; the next accepted sample pairs
again (a restarted controller or supervisor).
"""

from __future__ import annotations

import dataclasses

__all__ = ['gid_text', 'Pairing']


def gid_text(gid) -> str:
    """A GID (bytes, or a sequence of byte values) as lowercase hex."""
    return bytes(int(b) & 0xFF for b in gid).hex()


@dataclasses.dataclass
class Pairing:
    """The publisher a node is paired with, and what the others sent.

    Attributes:
        topic: the topic's name, for messages.
        gid: GID (hex) of the paired publisher, '' when unpaired.
        last_wall: wall time (s, monotonic) of the paired publisher's last sample.
        on_graph: whether the paired publisher was seen on the graph since pairing (its
            first sample can come before discovery lists it).
        foreign: samples refused as another publisher's, since start.
        pairings: how often the node paired (1 after the first pairing).
        reported: GIDs (hex) of other publishers reported already.
    """

    topic: str
    gid: str = ''
    last_wall: float = 0.0
    on_graph: bool = False
    foreign: int = 0
    pairings: int = 0
    reported: set = dataclasses.field(default_factory=set)

    @property
    def paired(self) -> bool:
        """Whether the node listens to one publisher only."""
        return bool(self.gid)

    def own(self, gid: str, wall: float) -> bool:
        """Whether a sample of publisher gid (hex) is to be used: True when it is the paired
        publisher's, or when unpaired (the node then decides itself whether it pairs, see
        pair); False, counted, for another publisher's."""
        if not self.gid:
            return True
        if gid == self.gid:
            self.last_wall = wall
            return True
        self.foreign += 1
        return False

    def new_sender(self, gid: str) -> bool:
        """Whether gid is another publisher not reported before (then it is, from now)."""
        if gid == self.gid or gid in self.reported:
            return False
        self.reported.add(gid)
        return True

    def pair(self, gid: str, wall: float) -> bool:
        """Pair with publisher gid (hex) of an accepted sample; False when paired already."""
        if self.gid or not gid:
            return False
        self.gid, self.last_wall, self.on_graph = gid, wall, False
        self.pairings += 1
        self.reported.discard(gid)
        return True

    def check(self, wall: float, timeout_s: float, publishers: list[str]) -> str | None:
        """Give the pairing up if its publisher left the graph or was silent for timeout_s.

        Args:
            wall: wall time now, s (monotonic).
            timeout_s: longest silence of the paired publisher, s.
            publishers: GIDs (hex) of the topic's publishers on the graph now.

        Returns:
            Why the pairing was given up, or None when it holds (or there was none).
        """
        if not self.gid:
            return None
        if self.gid in publishers:
            self.on_graph = True
        reason = None
        if self.on_graph and self.gid not in publishers:
            reason = f'its publisher {self.gid} left the graph'
        elif wall - self.last_wall > timeout_s:
            reason = f'its publisher {self.gid} sent nothing for {wall - self.last_wall:.2f} s'
        if reason is not None:
            self.gid, self.on_graph = '', False
        return reason

    def drop(self) -> None:
        """Give the pairing up (the node found its publisher gone by its own measure)."""
        self.gid, self.on_graph = '', False

    def new_on_graph(self, publishers: list[str]) -> list[str]:
        """Publishers on the graph that are not the paired one and were not reported before
        (while unpaired: all of them, once there is more than one)."""
        if not self.gid and len(publishers) <= 1:
            return []
        return [g for g in publishers if self.new_sender(g)]
