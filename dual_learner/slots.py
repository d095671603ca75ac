"""The slots of the kernels' packed vectors P and W (params.py), one constant each: generated from
the schema by `python -m dual_learner.tools.slots_gen`; do not edit."""

# P: the cart-pole, the learners and the mixer
G = 0
M_CART = 1
M_POLE = 2
L_HALF = 3
MU_C = 4
MU_P = 5
GAIN = 6
X_LIM = 7
TH_LIM = 8
REF_X = 9
REF_TH = 10
R_X = 11
R_XD = 12
R_TH = 13
R_THD = 14
CLIP = 15
INIT_X = 16
INIT_TH = 17
INIT_UNIFORM = 18
INIT_SD_XD = 19
INIT_SD_THD = 20
INIT_PER_TRIAL = 21
MAX_STEPS = 22
MAX_TRIALS = 23
TWO_TRIAL = 24
ICO_RAW = 25
MU = 26
RULE = 27
THRESH = 28
ICO_TIMING = 29
ICO_START = 30
ACTOR_RAW = 31
CRITIC_RAW = 32
ALPHA = 33
LAM = 34
XI = 35
VMAX = 36
VMIN = 37
EXPL = 38
SIG_RATE = 39
BETA = 40
DECAY = 41
EXPL_CAP = 42
ELIG_DRAW = 43
UNIT_DRAW = 44
PRUNE = 45
ADD_BASES = 46
ADD_ACT = 47
ADD_TD = 48
ADD_WIDTH = 49
MAX_BASES = 50
TD_TERM = 51
TD_CLIP = 52
TD_TIMING = 53
ACTOR_RESET = 54
AC_START = 55
LEARN_CHECK = 56
ZETA = 57
ZETA_ALONE = 58
ADAPT_RATE = 59
ADAPT_SIGNAL = 60
DT = 61
ICO_ON = 62
AC_ON = 63
GAMMA = 64
COMB = 65
SWITCH = 66

# W: the robot's world
W_SX = 0
W_SY = 1
W_HEAD = 2
W_HRANGE = 3
W_GX = 4
W_GY = 5
W_BX = 6
W_BY = 7
W_SENSE = 8
W_REWARD_D = 9
W_REWARD_MODE = 10
W_RESET_D = 11
W_SPEED = 12
W_BASE = 13
W_UCLIP = 14
W_RADIUS = 15
W_REFLEX_GAIN = 16
W_MAX_TRIALS = 17
W_CHECK_AFTER = 18
W_SUCCESS_TEST = 19
W_STREAK = 20
W_STOP = 21
W_HALF = 22
W_MAX_STEPS = 23

P_SLOTS = (
    'G',
    'M_CART',
    'M_POLE',
    'L_HALF',
    'MU_C',
    'MU_P',
    'GAIN',
    'X_LIM',
    'TH_LIM',
    'REF_X',
    'REF_TH',
    'R_X',
    'R_XD',
    'R_TH',
    'R_THD',
    'CLIP',
    'INIT_X',
    'INIT_TH',
    'INIT_UNIFORM',
    'INIT_SD_XD',
    'INIT_SD_THD',
    'INIT_PER_TRIAL',
    'MAX_STEPS',
    'MAX_TRIALS',
    'TWO_TRIAL',
    'ICO_RAW',
    'MU',
    'RULE',
    'THRESH',
    'ICO_TIMING',
    'ICO_START',
    'ACTOR_RAW',
    'CRITIC_RAW',
    'ALPHA',
    'LAM',
    'XI',
    'VMAX',
    'VMIN',
    'EXPL',
    'SIG_RATE',
    'BETA',
    'DECAY',
    'EXPL_CAP',
    'ELIG_DRAW',
    'UNIT_DRAW',
    'PRUNE',
    'ADD_BASES',
    'ADD_ACT',
    'ADD_TD',
    'ADD_WIDTH',
    'MAX_BASES',
    'TD_TERM',
    'TD_CLIP',
    'TD_TIMING',
    'ACTOR_RESET',
    'AC_START',
    'LEARN_CHECK',
    'ZETA',
    'ZETA_ALONE',
    'ADAPT_RATE',
    'ADAPT_SIGNAL',
    'DT',
    'ICO_ON',
    'AC_ON',
    'GAMMA',
    'COMB',
    'SWITCH',
)
W_SLOTS = (
    'W_SX',
    'W_SY',
    'W_HEAD',
    'W_HRANGE',
    'W_GX',
    'W_GY',
    'W_BX',
    'W_BY',
    'W_SENSE',
    'W_REWARD_D',
    'W_REWARD_MODE',
    'W_RESET_D',
    'W_SPEED',
    'W_BASE',
    'W_UCLIP',
    'W_RADIUS',
    'W_REFLEX_GAIN',
    'W_MAX_TRIALS',
    'W_CHECK_AFTER',
    'W_SUCCESS_TEST',
    'W_STREAK',
    'W_STOP',
    'W_HALF',
    'W_MAX_STEPS',
)
