"""`python -m mazebot` runs the command line."""

from mazebot.cli import main

main()
