"""The launcher's settings: timeouts, node names and exit codes (cpg_walker.bringup.run and
cpg_walker.bringup.launcher read them here)."""

from __future__ import annotations

from cpg_walker.common.errors import CpgWalkerError

DEFAULT_SCENARIO = 'transition_method2'
FALL_GRACE_S = 1.0         # wall s between a fall event and the end of the run
MAX_SIM_TIME_MARGIN_S = 1.0   # walker_sim's own limit lies this far past the run's end
#: Wall s from the last node's start until sim time first advances (every node up; a
#: loaded machine compiling the kernels for the first time can take minutes).
START_TIMEOUT_S = 300.0
STALL_TIMEOUT_S = 10.0     # wall s without sim time advancing before the run is abandoned
DISCOVERY_TIMEOUT_S = 15.0   # wall s to see the other nodes before the controller starts
#: Topics (relative) whose writers the recorder must be matched with before the controller
#: starts the walk: walker_sim's, the scenario's targets and the supervisor's drive.
RECORDED_BEFORE_START = ('clock', 'joint_states', 'odom', 'foot_contacts', 'gait_events',
                         'gait/desired_speed', 'cpg/drive')
#: Wall s after SIGINT before SIGKILL, per stage: more than walker_sim's wait for its
#: readers' acknowledgements (ACK_WAIT_S, 10 s) and the recorder's drain (at most 3 s).
STOP_TIMEOUT_S = 12.0
DRAIN_S = 0.5              # wall s the recorder gets for its queue once the others ended
PROGRESS_PERIOD_S = 1.0    # wall s between progress lines
ON_FALL = ('stop', 'reset')   # walker_sim's on_fall choices
RECORDER = 'bag_recorder'
SIMULATOR = 'walker_sim'
CONTROLLER = 'cpg_controller'
EXIT_ON_SIGNAL = {2: 130, 15: 143}   # SIGINT, SIGTERM: the shells' convention
EXIT_CUT_SHORT = 3   # the wall-time limit ended the run before its sim time was done


class BringupError(CpgWalkerError):
    """The run cannot start or a node failed while it ran."""
