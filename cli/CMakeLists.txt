# The sightline command.
