"""Shared tooling for the walker: command line, bag recording and replay, analysis."""
