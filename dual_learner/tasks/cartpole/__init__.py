"""The cart-pole of Sec. 5.1 (Figs. 6-12)."""
