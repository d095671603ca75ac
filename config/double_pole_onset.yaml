# An overlay on double_pole (`--config double_pole_onset` loads both): Eq. 2 read as the signed
# correlation at the reflex's onset (rho_k += mu x_k dx0, open §2), whose weights may turn
# negative, where the authors' reading only grows them (docs/REPORT.md, "The double pole").
ico_learner:
  ros__parameters:
    rule: onset
