"""Rig simulators: a mock rig for each protocol (native, Moog 6DOF2000E, template), the server
that runs one on a transport, and the helper that runs it as a separate process.
"""
