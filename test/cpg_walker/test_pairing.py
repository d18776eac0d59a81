"""cpg_walker.ros.pairing: which publisher of a topic a node listens to."""

from cpg_walker.ros.pairing import gid_text, Pairing

A, B = 'aa' * 16, 'bb' * 16


def test_pairs_with_the_first_accepted_publisher_and_refuses_the_others():
    pairing = Pairing('joint_commands')
    assert pairing.own(B, 0.0) and pairing.own(A, 0.0)   # unpaired: the node decides
    assert pairing.pair(A, 1.0) and not pairing.pair(B, 1.0)
    assert pairing.own(A, 2.0) and pairing.last_wall == 2.0
    assert not pairing.own(B, 2.0) and not pairing.own(B, 2.1)
    assert pairing.foreign == 2 and pairing.gid == A
    assert pairing.new_sender(B) and not pairing.new_sender(B) and not pairing.new_sender(A)


def test_the_pairing_ends_when_its_publisher_leaves_the_graph_or_falls_silent():
    pairing = Pairing('joint_commands')
    pairing.pair(A, 0.0)
    # Its first sample may come before discovery lists it: not gone yet.
    assert pairing.check(0.1, 1.0, []) is None and pairing.paired
    assert pairing.check(0.2, 1.0, [A, B]) is None
    assert 'left the graph' in pairing.check(0.3, 1.0, [B]) and not pairing.paired
    assert pairing.own(B, 0.4) and pairing.pair(B, 0.4) and pairing.pairings == 2
    assert 'sent nothing for 1.60 s' in pairing.check(2.0, 1.0, [B])
    pairing.pair(A, 3.0)
    pairing.drop()
    assert not pairing.paired


def test_reports_each_other_publisher_on_the_graph_once():
    pairing = Pairing('cpg/drive')
    assert pairing.new_on_graph([A]) == []   # alone and unpaired: nothing to report
    pairing.pair(A, 0.0)
    assert pairing.new_on_graph([A, B]) == [B]
    assert pairing.new_on_graph([A, B]) == []


def test_gid_text():
    assert gid_text([1, 15, 255]) == '010fff' and gid_text(b'\x00\x10') == '0010'
