"""The mobile robot of Sec. 5.2 (Figs. 13-20)."""
