"""Waves: spectra and spreading, the component sea, the FFT ocean surface, sampling it at
points, and the named sea states.
"""
