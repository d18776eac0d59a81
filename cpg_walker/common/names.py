"""The names every topic and every layer share (the README's topic table): the one home.

Joint order on joint_states, joint_commands and cpg/state; contact point order on
foot_contacts; the two sides.
"""

SIDES = ('left', 'right')
JOINTS = ('hip', 'knee', 'ankle')
JOINT_NAMES = tuple(f'{side}_{joint}' for side in SIDES for joint in JOINTS)
CONTACT_NAMES = tuple(f'{side}_{point}' for side in SIDES for point in ('heel', 'toe'))
