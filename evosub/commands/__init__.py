"""The work behind the CLI's commands: replay, pretrain, export, demo, validate, and the run
commands (evolve, resume, plot, replay and graph of a run folder). Each is callable from
Python; :mod:`evosub.cli` only parses arguments and prints.
"""
