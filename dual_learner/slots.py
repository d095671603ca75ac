"""The slots of the kernels' packed vectors P, C and W (packing.py), one constant each: generated
from the schema by `python -m dual_learner.tools.slots_gen`; do not edit."""

# P: the learners and the mixer
ICO_RAW = 0
MU = 1
RULE = 2
THRESH = 3
ICO_TIMING = 4
ICO_START = 5
ACTOR_RAW = 6
CRITIC_RAW = 7
ALPHA = 8
LAM = 9
XI = 10
VMAX = 11
VMIN = 12
EXPL = 13
SIG_RATE = 14
BETA = 15
DECAY = 16
EXPL_CAP = 17
ELIG_DRAW = 18
UNIT_DRAW = 19
PRUNE = 20
ADD_BASES = 21
ADD_ACT = 22
ADD_TD = 23
ADD_WIDTH = 24
MAX_BASES = 25
TD_TERM = 26
TD_CLIP = 27
TD_TIMING = 28
ACTOR_RESET = 29
AC_START = 30
LEARN_CHECK = 31
ZETA = 32
ZETA_ALONE = 33
ADAPT_RATE = 34
ADAPT_SIGNAL = 35
DT = 36
ICO_ON = 37
AC_ON = 38
GAMMA = 39
COMB = 40
SWITCH = 41

# C: the cart-pole's plant
C_G = 0
C_M_CART = 1
C_M_POLE = 2
C_L_HALF = 3
C_MU_C = 4
C_MU_P = 5
C_GAIN = 6
C_X_LIM = 7
C_TH_LIM = 8
C_REF_X = 9
C_REF_TH = 10
C_R_X = 11
C_R_XD = 12
C_R_TH = 13
C_R_THD = 14
C_CLIP = 15
C_INIT_X = 16
C_INIT_TH = 17
C_INIT_UNIFORM = 18
C_INIT_SD_XD = 19
C_INIT_SD_THD = 20
C_INIT_PER_TRIAL = 21
C_MAX_STEPS = 22
C_MAX_TRIALS = 23
C_TWO_TRIAL = 24
C_DT = 25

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
C_SLOTS = (
    'C_G',
    'C_M_CART',
    'C_M_POLE',
    'C_L_HALF',
    'C_MU_C',
    'C_MU_P',
    'C_GAIN',
    'C_X_LIM',
    'C_TH_LIM',
    'C_REF_X',
    'C_REF_TH',
    'C_R_X',
    'C_R_XD',
    'C_R_TH',
    'C_R_THD',
    'C_CLIP',
    'C_INIT_X',
    'C_INIT_TH',
    'C_INIT_UNIFORM',
    'C_INIT_SD_XD',
    'C_INIT_SD_THD',
    'C_INIT_PER_TRIAL',
    'C_MAX_STEPS',
    'C_MAX_TRIALS',
    'C_TWO_TRIAL',
    'C_DT',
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
